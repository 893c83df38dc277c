// The simulated field trial's set-up: the paper's agent and the robot's, configured for the simulated
// robot, and one encounter (scene, frame, object voxels, descriptor).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "feeler/agent.hpp"
#include "feeler/descriptor/line_histogram.hpp"
#include "feeler/memory/evaluation.hpp"
#include "feeler/sim.hpp"

namespace field_trial {

using namespace feeler;

/// The paper's agent: line histogram, weighted L1 with similarity 1 - d and the fixed skip threshold, so its rows
/// compare with the paper's.
using PaperAgent = FixedThresholdAgent<LineHistogram<>, PaperMemory<>>;
/// The robot's own agent of the paper's experiments (Fig. 3's loop, Fig. 9): the recommended descriptor and the
/// calibrated memory, acting by the fixed threshold as when these experiments were set up.
using RobotAgent = FixedThresholdAgent<>;

/// The simulated robot's settings with the antenna mount its own calibration estimated (calibration_trial.hpp).
inline AgentSettings calibrated_settings(const Isometry3<float>& T_antenna_camera,
                                         float skip_confidence = AgentSettings{}.skip_confidence) {
  AgentSettings s = sim::agent_settings(skip_confidence);
  s.T_antenna_camera = T_antenna_camera;
  return s;
}

inline PaperAgent make_agent(const Isometry3<float>& T_antenna_camera, float skip_confidence, float alpha,
                             std::size_t k = 5) {
  const LineHistogram<> histogram;
  return PaperAgent(calibrated_settings(T_antenna_camera, skip_confidence), histogram,
                    PaperMemory<>({.layout = histogram.layout(), .k = k}), sim::haptic_planner(alpha));
}

/// The robot's own agent: the recommended descriptor, the calibrated memory, the thresholds derived for them.
inline RobotAgent make_robot_agent(const Isometry3<float>& T_antenna_camera) {
  return RobotAgent(calibrated_settings(T_antenna_camera), LocalGeometry(), Memory<>(LocalGeometry().layout()),
                    sim::haptic_planner());
}

/// The mission runner's clock in the demo: the event count, so results.json does not depend on the machine.
struct StepClock {
  double t = 0;
  double now_s() { return t += 1; }
};

/// One approach to one object: the scene, what the camera saw and what the agent made of it.
struct Encounter {
  sim::ObjectKind kind{};
  std::uint64_t seed = 0;
  sim::Scene scene;
  Cloud<float> frame;
  Cloud<float> object;  ///< voxel centroids in reach above the ground (camera frame)
  std::vector<float> descriptor;
  bool traversable() const { return scene.object.traversable; }
  Label truth() const { return traversable() ? Label::Traversable : Label::NotTraversable; }
};

namespace detail {
inline Encounter seen(PaperAgent& agent, const sim::DepthCamera& camera, Encounter e, std::uint64_t noise_seed) {
  e.frame = camera.render(e.scene.world, e.scene.T_world_camera, noise_seed);
  e.object = agent.perceive(e.frame).centroids;
  const auto d = agent.describe(e.object);
  e.descriptor.assign(d.begin(), d.end());
  return e;
}
}  // namespace detail

/// The first approach to the object instance `seed` of `kind`.
inline Encounter encounter(PaperAgent& agent, const sim::DepthCamera& camera, sim::ObjectKind kind, std::uint64_t seed,
                           sim::Backdrop backdrop = sim::Backdrop::Open) {
  return detail::seen(agent, camera, {kind, seed, sim::make_scene(kind, seed, backdrop), {}, {}, {}}, seed * 7919 + 1);
}

/// The same instance met again from another approach (`view` >= 1 turns it and draws distance and noise anew).
inline Encounter encounter_view(PaperAgent& agent, const sim::DepthCamera& camera, sim::ObjectKind kind,
                                std::uint64_t seed, std::uint64_t view) {
  return detail::seen(agent, camera, {kind, seed, sim::make_scene_view(kind, seed, view), {}, {}, {}},
                      seed * 7919 + 1 + 104729 * view);
}

}  // namespace field_trial
