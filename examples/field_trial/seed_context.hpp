// What every experiment of one seed shares: the camera, the antenna calibration the robot ran first (paper
// II.B), the paper's agent, the data sets it perceived (paper III.A-B) and the labels its probes gave them.
// Each experiment reads it and adds its own offset to the seed's base, so no two experiments share a draw.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "calibration_trial.hpp"
#include "demo_options.hpp"
#include "trial.hpp"

namespace field_trial {

using feeler::sim::ObjectKind;

// The paper's agent's alpha: ours, not the paper's (paper II.F and III.C call alpha empirical and give no value);
// 0.8 is the middle of Fig. 10's range. The planner's default, 1, suits the calibrated memory.
inline constexpr float kAlpha = 0.8f;
// Every paper agent probes every encounter (paper III: each encounter is an interaction), so none has a skip level.
inline constexpr float kNeverSkip = 2.0f;
inline constexpr std::uint64_t kCalibrationOffset = 50001;  // the seed's own calibration and the calibration study

/// The camera of every experiment; --quick's has a quarter of the pixels and the same field of view.
inline sim::DepthCamera trial_camera(const Sizes& sizes) {
  return sizes.half_vga
             ? sim::DepthCamera(
                   {.width_px = 320, .height_px = 240, .fx_px = 262.5, .fy_px = 262.5, .cx_px = 159.5, .cy_px = 119.5})
             : sim::DepthCamera();
}

/// The data one seed draws: data set 1 (first approach to each object), further approaches to the same
/// instances (Fig. 7), and the two novel objects met from many approaches (data set 2, Fig. 9, Fig. 10).
/// The paper's agent at one encounter: its recall before the probe, and the probe's label (what it learned).
struct Met {
  float confidence = 0;
  Label recalled = Label::Unknown;
  Action action = Action::NoObject;
  Label label = Label::Unknown;
};

struct DataSets {
  std::vector<Encounter> set1;
  std::vector<Encounter> set1_views;      ///< views_per_object approaches to each set 1 object, the first is set1's
  std::vector<std::uint64_t> view_group;  ///< the object (index into data set 1) of each view
  std::vector<Encounter> set2;            ///< novel object 1's encounters, then novel object 2's
  std::vector<Encounter> fig10_queries;   ///< further approaches to novel object 1
  /// The label of each data set 1 object as the robot learned it (paper III.A: it "engaged on the interaction
  /// process so as to determine whether the object is traversable"): a fresh agent's probe, the full plan.
  std::vector<Label> set1_probed;
  std::vector<Met> set2_met;  ///< Fig. 9's learner at each data set 2 encounter: data set 2's labels are its probes'
};

struct SeedContext {
  const sim::DepthCamera& camera;
  const Sizes& sizes;
  std::uint64_t seed;
  std::uint64_t seed_base;       ///< the seed spread out: each experiment adds its own offset
  TrialCalibration calibration;  ///< run first; every agent of this seed uses its T_antenna_camera
  PaperAgent agent;              ///< never skips; perceives every encounter, plans Table I and Fig. 4
  DataSets data;
  const Isometry3<float>& T() const { return calibration.T_antenna_camera; }
};

inline void draw_data_sets(SeedContext& c) {
  for (ObjectKind k : sim::kDataSet1)
    c.data.set1.push_back(encounter(c.agent, c.camera, k, c.seed_base + 1 + std::uint64_t(k)));
  for (std::size_t i = 0; i < 9; ++i)
    for (int v = 0; v < c.sizes.views_per_object; ++v) {
      const Encounter& first = c.data.set1[i];
      c.data.set1_views.push_back(v == 0 ? first
                                         : encounter_view(c.agent, c.camera, first.kind, first.seed, std::uint64_t(v)));
      c.data.view_group.push_back(i);
    }
  // The novel objects: one instance each, met from novel_encounters approaches (paper III.B: "from various angles").
  const int n = c.sizes.novel_encounters;
  for (std::size_t o = 0; o < 2; ++o)
    for (int v = 0; v < n; ++v)
      c.data.set2.push_back(
          encounter_view(c.agent, c.camera, sim::kDataSet2[o], c.seed_base + 20001 + o, std::uint64_t(v)));
  for (int q = 0; q < c.sizes.fig10_queries; ++q)
    c.data.fig10_queries.push_back(
        encounter_view(c.agent, c.camera, ObjectKind::NovelTraversable, c.seed_base + 20001, std::uint64_t(n + q)));
}

/// The labels the data sets hold, as the paper's robot got them: a probe at the first meeting of each data set 1
/// object, then Fig. 9's learner (data set 1 in memory, never skipping) meeting data set 2 encounter by encounter
/// and learning each probe (paper III.B: "the memory grows with the result of each of the new interactions").
inline void label_data_sets(SeedContext& c) {
  for (const Encounter& e : c.data.set1) {
    PaperAgent fresh = make_agent(c.T(), kNeverSkip, kAlpha);
    sim::SimAntenna antenna(e.scene.world, e.scene.T_world_camera);
    c.data.set1_probed.push_back(fresh.assess(e.frame, antenna, 0).label);
  }
  PaperAgent learner = make_agent(c.T(), kNeverSkip, kAlpha);
  for (std::size_t i = 0; i < c.data.set1.size(); ++i)
    if (c.data.set1_probed[i] != Label::Unknown)
      learner.learn(c.data.set1[i].descriptor, c.data.set1_probed[i], 0, Source::Probe);
  for (std::size_t i = 0; i < c.data.set2.size(); ++i) {
    const Encounter& e = c.data.set2[i];
    sim::SimAntenna antenna(e.scene.world, e.scene.T_world_camera);
    const Decision<float> d = learner.assess(e.frame, antenna, double(i + 1));
    c.data.set2_met.push_back({d.recall.confidence, d.recall.label, d.action, d.label});
  }
}

/// Seed `seed`'s context: the robot calibrates its antenna before anything else (paper II.B), and only the
/// estimate reaches the agents; then the paper's agent perceives the data sets. Throws if the calibration fails.
inline SeedContext make_seed_context(const sim::DepthCamera& camera, const Sizes& sizes, std::uint64_t seed) {
  const std::uint64_t seed_base = seed * 1000003;
  TrialCalibration calibration = calibrate_in_trial(camera, study_seed(seed_base + kCalibrationOffset, kTrialGrid, 0));
  if (!calibration.result.ok())
    throw std::runtime_error("seed " + std::to_string(seed) +
                             ": the babbling calibration failed: " + to_string(calibration.result.status));
  const Isometry3<float> T = calibration.T_antenna_camera;
  SeedContext c{camera, sizes, seed, seed_base, std::move(calibration), make_agent(T, kNeverSkip, kAlpha), {}};
  draw_data_sets(c);
  label_data_sets(c);
  return c;
}

/// The paper's memory (line histogram, weighted L1) holding `es` with their true labels: hand-labelled, as the
/// paper's Fig. 7 training set was (paper III.B).
inline PaperMemory<> hand_labelled_memory_of(const std::vector<Encounter>& es, std::size_t k) {
  PaperMemory<> m({.layout = LineHistogram<>().layout(), .k = k});
  for (std::size_t i = 0; i < es.size(); ++i) m.add(es[i].descriptor, es[i].truth(), double(i), Source::External);
  return m;
}

/// Data set 2's labels: those of Fig. 9's learner's probes.
inline std::vector<Label> set2_labels(const SeedContext& c) {
  std::vector<Label> out;
  for (const Met& m : c.data.set2_met) out.push_back(m.label);
  return out;
}
/// The paper's memory holding the first labels.size() of `es`, each with its label (a probe's: an Unknown, from a
/// probe that gave none, is left out).
inline PaperMemory<> probed_memory_of(const std::vector<Encounter>& es, const std::vector<Label>& labels,
                                      std::size_t k) {
  PaperMemory<> m({.layout = LineHistogram<>().layout(), .k = k});
  for (std::size_t i = 0; i < labels.size() && i < es.size(); ++i)
    if (labels[i] != Label::Unknown) m.add(es[i].descriptor, labels[i], double(i), Source::Probe);
  return m;
}

}  // namespace field_trial
