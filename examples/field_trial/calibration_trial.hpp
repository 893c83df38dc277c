// The babbling calibration (paper II.B, thesis Algorithm 1) as the first step of every simulated field trial,
// and our calibration study: the error of the estimated T_antenna_camera against the number of babbling poses
// and against the sensor's noise. Only the simulator knows the true mount; the
// agent is given the estimate, and the truth only serves to print the error.
#pragma once

#include <cstdint>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "feeler/calibration.hpp"
#include "feeler/sim.hpp"

namespace field_trial {

using namespace feeler;

/// The babbling grids of the experiment: pan x tilt x extension steps, n poses each. Fewer than six
/// poses leave the pair RANSAC (4 inliers of a 1 cm band) nothing to reject with.
struct StudyGrid {
  std::size_t pan_steps, tilt_steps;
  std::vector<double> extension_shares;
  std::size_t poses() const { return pan_steps * tilt_steps * extension_shares.size(); }
};
inline const std::vector<StudyGrid>& study_grids() {
  static const std::vector<StudyGrid> grids = {
      {3, 2, {0.75}}, {3, 2, {0.55, 0.95}}, {3, 3, {0.55, 0.95}}, {5, 3, {0.55, 0.75, 0.95}}};
  return grids;
}
inline constexpr std::size_t kTrialGrid = 3;  ///< the field trial calibrates with the library's default grid (45)
/// The sensor's axial noise as a multiple of the Kinect model's (DepthCamera's default sigma(z)).
inline constexpr double kStudyNoise[3] = {1, 2, 4};

/// How far the estimate lies from the simulator's mount.
struct CalibrationError {
  bool ok = false;
  std::size_t poses = 0, used = 0;
  double translation_mm = 0, rotation_deg = 0;
  double rms_mm = 0;  ///< the fit's own residual: what a robot without the truth sees
};

/// One calibration at the robot's start: the antenna babbles in front of an empty stretch of ground with a
/// wall 1.5 m ahead (beyond its reach: background the model must learn), the robot standing still.
struct TrialCalibration {
  CalibrationResult result;
  CalibrationError error;
  Isometry3<float> T_antenna_camera = Isometry3<float>::Identity();  ///< the estimate, for the agent
};

inline sim::DepthCamera noisier(const sim::DepthCamera& camera, double noise_scale) {
  sim::DepthCamera::Settings s = camera.settings();
  s.noise_base_m *= noise_scale;
  s.noise_quadratic_per_m *= noise_scale;
  return sim::DepthCamera(s);
}

inline TrialCalibration calibrate_in_trial(const sim::DepthCamera& camera, std::uint64_t seed,
                                           const StudyGrid& grid = study_grids()[kTrialGrid], double noise_scale = 1) {
  sim::World world;
  world.add(sim::make_ground());
  world.add({sim::Box{Eigen::Vector3d(0, -0.5, 1.55), Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.5, 0.5, 0.05)},
             sim::Material::Rigid});
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  T_world_camera.translation() = Eigen::Vector3d(0, -sim::SceneSettings{}.camera_height_m, 0);
  const sim::DepthCamera sensor = noisier(camera, noise_scale);
  sim::CalibrationRig rig(world, sensor, T_world_camera, {.frame_seed = seed});

  const std::vector<JointTarget> poses = babbling_poses(
      rig.kinematics(),
      {.pan_steps = grid.pan_steps, .tilt_steps = grid.tilt_steps, .extension_shares = grid.extension_shares});
  // Parked pointing right, out of view, while the background is learned.
  Calibrator<float> calibrator({.park_pose = JointTarget{std::numbers::pi / 2, 0, 0.05}, .seed = seed});
  TrialCalibration out;
  out.result = calibrator.calibrate(rig, rig, rig.kinematics(), poses);
  out.error.poses = poses.size();
  out.error.used = out.result.count(PoseOutcome::Used);
  out.error.ok = out.result.ok();
  if (!out.error.ok) return out;
  const Eigen::Isometry3d truth = rig.T_antenna_camera();
  out.error.translation_mm = 1000 * (out.result.T_antenna_camera.translation() - truth.translation()).norm();
  out.error.rotation_deg =
      Eigen::AngleAxisd(out.result.T_antenna_camera.linear().transpose() * truth.linear()).angle() * 180 /
      std::numbers::pi;
  out.error.rms_mm = 1000 * out.result.rms_m;
  out.T_antenna_camera = out.result.T_antenna_camera.cast<float>();
  return out;
}

/// The seed of the experiment's cell (grid, noise); the field trial's own calibration is cell (kTrialGrid, 0).
inline std::uint64_t study_seed(std::uint64_t seed, std::size_t grid, std::size_t noise) {
  return seed + 7 * grid + 101 * noise;
}

/// The experiment for one seed: [grid][noise] (only the 1x noise column unless `full`). `trial` is the field
/// trial's calibration from study_seed(seed, kTrialGrid, 0), reused rather than run twice.
inline std::vector<std::vector<CalibrationError>> calibration_study(const sim::DepthCamera& camera, std::uint64_t seed,
                                                                    const CalibrationError& trial, bool full) {
  std::vector<std::vector<CalibrationError>> cells(study_grids().size());
  for (std::size_t g = 0; g < cells.size(); ++g)
    for (std::size_t n = 0; n < (full ? std::size(kStudyNoise) : 1); ++n)
      cells[g].push_back(
          g == kTrialGrid && n == 0
              ? trial
              : calibrate_in_trial(camera, study_seed(seed, g, n), study_grids()[g], kStudyNoise[n]).error);
  return cells;
}

}  // namespace field_trial
