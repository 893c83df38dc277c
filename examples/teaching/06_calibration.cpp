// Lesson 06: calibration from babbling (paper II.B, thesis Algorithm 1): where is the antenna in the
// camera's view? Learn the empty scene, move the tip through poses, find the tip ball in each frame,
// and fit the rigid transform between where the joints put the tip and where the camera saw it.
// Look at: the per-pose outcomes and residuals, and the recovered T_antenna_camera against the truth.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <feeler/calibration.hpp>
#include <feeler/sim.hpp>

#include "lesson.hpp"

namespace sim = feeler::sim;

int main() {
  std::printf("Lesson 06: calibration from babbling\n\n");
  constexpr double kDeg = std::numbers::pi / 180;
  sim::World world;
  world.add(sim::make_ground());
  world.add(
      {sim::Box{Eigen::Vector3d(-0.5, -0.15, 1.2), Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.15, 0.15, 0.15)},
       sim::Material::Rigid});  // clutter: the background model must learn to ignore it
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  T_world_camera.translation() = Eigen::Vector3d(0, -0.3, 0);  // camera 30 cm above the ground
  const sim::DepthCamera camera(
      {.width_px = 320, .height_px = 240, .fx_px = 262.5, .fy_px = 262.5, .cx_px = 159.5, .cy_px = 119.5});
  // The rig is antenna and camera in one (the simulator keeps them apart, as real hardware does): each
  // frame shows the tip and the rod where the last move left them. Joint 5 cm right of, 10 cm below the camera.
  sim::CalibrationRig rig(world, camera, T_world_camera);
  const sim::SimAntenna& antenna = rig.antenna();

  // Poses spread in pan, tilt and depth: pairs on one plane leave the rotation about it unknown.
  std::vector<feeler::JointTarget> poses =
      feeler::babbling_poses(antenna.kinematics(), {.pan_half_range_rad = 15 * kDeg,
                                                    .tilt_half_range_rad = 8 * kDeg,
                                                    .pan_steps = 3,
                                                    .tilt_steps = 3,
                                                    .extension_shares = {0.55, 0.8}});
  poses.push_back({-70 * kDeg, 0, 0.6});  // the tip leaves the view: no foreground, skipped
  poses.push_back({2.0, 0, 0.6});         // beyond the pan limit: never commanded

  feeler::Calibrator<float> calibrator(
      {.park_pose = feeler::JointTarget{std::numbers::pi / 2, 0, 0.05}});  // out of view
  const feeler::CalibrationResult result = calibrator.calibrate(rig, rig, antenna.kinematics(), poses);

  std::printf("pose  pan deg tilt deg ext m   outcome                   tip seen in C (m)        residual mm\n");
  for (std::size_t i = 0; i < result.poses.size(); ++i) {
    const feeler::PoseReport& p = result.poses[i];
    std::printf("%3zu   %6.1f %6.1f  %.2f   %-24s", i, p.target.pan_rad / kDeg, p.target.tilt_rad / kDeg,
                p.target.extension_m, feeler::to_string(p.outcome));
    if (p.tip_camera_m)
      std::printf("  %6.3f %6.3f %6.3f", p.tip_camera_m->x(), p.tip_camera_m->y(), p.tip_camera_m->z());
    if (p.residual_m) std::printf("   %5.2f", *p.residual_m * 1000);
    std::printf("\n");
  }

  // The truth is known only in simulation: that is what makes this a lesson and not a hope.
  const Eigen::Isometry3d truth = rig.T_antenna_camera();
  const Eigen::Vector3d t = result.T_antenna_camera.translation();
  const double translation_error_m = (t - truth.translation()).norm();
  const double rotation_error_deg =
      Eigen::AngleAxisd(result.T_antenna_camera.linear().transpose() * truth.linear()).angle() / kDeg;
  std::printf("\nstatus: %s; %zu of %zu poses used; rms %.2f mm, max %.2f mm\n", feeler::to_string(result.status),
              result.count(feeler::PoseOutcome::Used), poses.size(), result.rms_m * 1000, result.max_residual_m * 1000);
  std::printf("T_antenna_camera translation (%.4f, %.4f, %.4f) m, truth (%.4f, %.4f, %.4f) m\n", t.x(), t.y(), t.z(),
              truth.translation().x(), truth.translation().y(), truth.translation().z());
  std::printf("error: %.2f mm, %.3f deg\n", translation_error_m * 1000, rotation_error_deg);

  lesson::expect(result.ok(), "calibration succeeds");
  lesson::expect(result.count(feeler::PoseOutcome::OutsideLimits) == 1, "the pose beyond the limit is refused");
  lesson::expect(result.poses[18].outcome != feeler::PoseOutcome::Used, "the hidden pose is skipped");
  lesson::expect(translation_error_m < 0.005 && rotation_error_deg < 1.0, "the transform is recovered");
  std::printf("\nWhat to look at: sub-millimetre residuals from a noisy sensor; the ball fit uses every tip pixel.\n");
  std::printf("lesson 06 done\n");
}
