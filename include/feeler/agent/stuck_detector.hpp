// Being stuck while traversing (paper II.A, Fig. 3: "the robot may find itself stuck and, consequently,
// needs to update the memory"): commanded motion against progress measured apart from the wheels.
#pragma once

#include <cmath>
#include <cstddef>
#include <deque>

#include "feeler/agent/robot_base.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

class StuckDetector {
 public:
  /// Neither value is in the paper, which gives no detector. With 5 cm steps and 1 cm of measurement
  /// noise per step, three steps of free driving measure 15 +- 1.7 cm and three stuck ones 0 +- 1.7 cm:
  /// the 30% line lies 6 sigma from the first and 2.6 sigma from the second (tests/agent/stuck_detector.cpp).
  struct Settings {
    double window_m = 0.15;           ///< commanded distance over which progress is judged
    double min_progress_ratio = 0.3;  ///< stuck when the window's measured progress is below this share
  };

  /// Where the detector stands after a step.
  struct State {
    bool stuck = false;
    double commanded_m = 0;  ///< in the window
    double measured_m = 0;   ///< in the window
    bool judged = false;     ///< the window held window_m of commands (before that, never stuck)
  };

  StuckDetector() : StuckDetector(Settings{}) {}
  explicit StuckDetector(const Settings& s) : s_(s) {
    FEELER_CHECK(std::isfinite(s.window_m) && s.window_m > 0, "StuckDetector::Settings",
                 "window_m must be finite and > 0");
    FEELER_CHECK(std::isfinite(s.min_progress_ratio) && s.min_progress_ratio > 0 && s.min_progress_ratio <= 1,
                 "StuckDetector::Settings", "min_progress_ratio must be in (0, 1]");
  }

  const Settings& settings() const { return s_; }

  /// A new traversal: forget the steps so far.
  void reset() {
    steps_.clear();
    state_ = {};
  }

  /// One drive command's motion. The oldest steps leave the window while the others still hold window_m.
  const State& update(const BaseMotion& m) {
    FEELER_CHECK(std::isfinite(m.commanded_m) && m.commanded_m >= 0 && std::isfinite(m.measured_m),
                 "StuckDetector::update", "commanded_m must be finite and >= 0, measured_m finite");
    steps_.push_back(m);
    while (steps_.size() > 1 && commanded(1) >= s_.window_m) steps_.pop_front();
    state_.commanded_m = commanded(0);
    state_.measured_m = 0;
    for (const BaseMotion& s : steps_) state_.measured_m += s.measured_m;
    // Three 5 cm steps sum to an ulp below 0.15: a window of window_m up to rounding is full.
    state_.judged = state_.commanded_m >= s_.window_m * (1 - 1e-9);
    state_.stuck = state_.judged && state_.measured_m < s_.min_progress_ratio * state_.commanded_m;
    return state_;
  }

  const State& state() const { return state_; }

 private:
  /// Commanded distance of the window's steps from `first` on (summed afresh: a running sum would drift).
  double commanded(std::size_t first) const {
    double sum = 0;
    for (std::size_t i = first; i < steps_.size(); ++i) sum += steps_[i].commanded_m;
    return sum;
  }

  Settings s_;
  std::deque<BaseMotion> steps_;
  State state_;
};

}  // namespace feeler
