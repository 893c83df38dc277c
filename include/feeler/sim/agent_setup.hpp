// The agent's and the haptic planner's settings for the simulated robot: where its antenna sits,
// where its ground is, how high its joint is. Examples and tests that run an agent in simulation
// take them from here rather than copying them.
#pragma once

#include "feeler/agent/agent.hpp"
#include "feeler/planner/haptic_planner.hpp"
#include "feeler/sim/antenna.hpp"
#include "feeler/sim/scene.hpp"

namespace feeler::sim {

/// p_A = T_antenna_camera * p_C for a SimAntenna mount (the default one unless given): the truth that
/// calibration (paper II.B) should recover.
inline Isometry3<float> T_antenna_camera(const SimAntenna::Settings& antenna = {}) {
  Isometry3<float> T_camera_antenna = Isometry3<float>::Identity();
  T_camera_antenna.linear() = antenna.rotation_in_camera.cast<float>();
  T_camera_antenna.translation() = antenna.joint_in_camera_m.cast<float>();
  return T_camera_antenna.inverse();
}

/// `skip_confidence`: the paper gives no level. The default 0.8 is ours for the calibrated memory; for the paper's
/// 1 - d, which reads higher for the same evidence, the agent tests use 0.9 (also ours).
inline AgentSettings agent_settings(float skip_confidence = AgentSettings{}.skip_confidence) {
  AgentSettings s;
  s.skip_confidence = skip_confidence;
  s.T_antenna_camera = T_antenna_camera();
  s.ground_y_m = float(SceneSettings{}.camera_height_m);  // the scene's camera is this high (y down)
  return s;
}

/// `alpha`: the paper gives no value. The default 1 is ours for the calibrated memory; the demo's paper agent uses
/// 0.8 (also ours).
inline PlannerSettings<float> planner_settings(float alpha = PlannerSettings<float>{}.alpha) {
  PlannerSettings<float> p;
  // The joint hangs below the camera by its mount's y (y down): 0.3 - 0.1 = 0.2 m above the ground.
  p.joint_height_m = float(SceneSettings{}.camera_height_m - SimAntenna::Settings{}.joint_in_camera_m.y());
  p.alpha = alpha;
  return p;
}

/// The planner with planner_settings(alpha).
inline HapticPlanner<float> haptic_planner(float alpha = PlannerSettings<float>{}.alpha) {
  return HapticPlanner<float>(planner_settings(alpha));
}

}  // namespace feeler::sim
