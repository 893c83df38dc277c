// The environment change gate of paper II.G: a reference gist taken when traversal starts, and
// the gate opens (reassess the scene) once |gist - reference| > rho (paper III.D: rho = 0.03).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/gist/gist_meter.hpp"

namespace feeler {

class GistGate {
 public:
  struct Settings {
    double rho = 0.03;  ///< paper III.D: density change threshold
    std::size_t consecutive_frames =
        1;                      ///< hysteresis, not in the paper: exceed rho this many evaluations in a row (1: off)
    double min_interval_s = 0;  ///< not in the paper: frames sooner than this after the last evaluation are recorded,
                                ///< not evaluated (0: off)
  };

  /// One entry of the raw series (the paper's Table III), for every frame given to update().
  struct Sample {
    double time_s = 0;
    double gist = 0;
    double difference = 0;   ///< |gist - reference|
    bool evaluated = false;  ///< false: within min_interval_s of the last evaluation, or the gate already open
    bool exceeded = false;   ///< evaluated and difference > rho
    bool open = false;       ///< the gate's state after this sample
  };

  GistGate() : GistGate(Settings{}) {}
  explicit GistGate(const Settings& settings) : settings_(settings) {
    FEELER_CHECK(std::isfinite(settings.rho) && settings.rho >= 0, "GistGate::Settings", "rho must be finite and >= 0");
    FEELER_CHECK(settings.consecutive_frames >= 1, "GistGate::Settings", "consecutive_frames must be >= 1");
    FEELER_CHECK(std::isfinite(settings.min_interval_s) && settings.min_interval_s >= 0, "GistGate::Settings",
                 "min_interval_s must be finite and >= 0");
  }

  const Settings& settings() const { return settings_; }

  /// Traversal starts: `reference` is the scene's gist now. Closes the gate, clears the series.
  void start(double reference, double time_s = 0) {
    FEELER_CHECK(std::isfinite(reference) && std::isfinite(time_s), "GistGate::start",
                 "reference and time_s must be finite");
    reference_ = reference;
    started_ = true;
    open_ = false;
    streak_ = 0;
    last_time_s_ = time_s;
    evaluations_ = 0;
    has_evaluated_ = false;
    series_.clear();
  }
  void start(const Gist& reference, double time_s = 0) { start(reference.value, time_s); }

  /// A progression step's gist; returns whether the gate is open (it stays open until start()).
  bool update(double gist, double time_s = 0) {
    FEELER_CHECK(started_, "GistGate::update", "call start() with the reference gist first");
    FEELER_CHECK(std::isfinite(gist), "GistGate::update", "gist must be finite");
    FEELER_CHECK(std::isfinite(time_s) && time_s >= last_time_s_, "GistGate::update",
                 "time_s must be finite and not earlier than the previous call");
    last_time_s_ = time_s;
    Sample s{time_s, gist, std::abs(gist - reference_), false, false, open_};
    if (!open_ && (!has_evaluated_ || time_s - last_evaluated_s_ >= settings_.min_interval_s)) {
      s.evaluated = true;
      has_evaluated_ = true;
      last_evaluated_s_ = time_s;
      ++evaluations_;
      s.exceeded = s.difference > settings_.rho;
      streak_ = s.exceeded ? streak_ + 1 : 0;
      if (streak_ >= settings_.consecutive_frames) {
        open_ = true;
        opened_at_ = evaluations_;
      }
      s.open = open_;
    }
    series_.push_back(s);
    return open_;
  }
  bool update(const Gist& gist, double time_s = 0) { return update(gist.value, time_s); }

  bool started() const { return started_; }
  bool open() const { return open_; }
  double reference() const { return reference_; }
  /// 1-based number of the evaluation that opened the gate (0 while closed).
  std::size_t opened_at_evaluation() const { return open_ ? opened_at_ : 0; }
  std::size_t evaluations() const { return evaluations_; }
  const std::vector<Sample>& series() const { return series_; }

 private:
  Settings settings_;
  double reference_ = 0;
  bool started_ = false;
  bool open_ = false;
  bool has_evaluated_ = false;
  std::size_t streak_ = 0;
  std::size_t evaluations_ = 0;
  std::size_t opened_at_ = 0;
  double last_time_s_ = 0;
  double last_evaluated_s_ = 0;
  std::vector<Sample> series_;
};

}  // namespace feeler
