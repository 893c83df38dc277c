// The calibration rig: frames show the tip and rod where the joints are, a rotated mount moves them as the
// mount says, and the library's babbling calibration recovers a mount the test perturbed on purpose.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "feeler/calibration/babbling.hpp"
#include "feeler/calibration/calibrator.hpp"
#include "feeler/sim/calibration_rig.hpp"
#include "support/sim_fixtures.hpp"

using feeler::CalibrationResult;
using feeler::Calibrator;
using feeler::Cloud;
using feeler::InvalidArgument;
using feeler::JointTarget;
using feeler::MoveStatus;
using feeler::PoseOutcome;
using namespace feeler::sim;
using feeler::test::kDeg;

namespace {

World ground_only() {
  World w;
  w.add(make_ground());
  return w;
}

Eigen::Isometry3d camera_at_bumper() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, -0.3, 0);  // 30 cm above the ground, level
  return T;
}

DepthCamera half_vga() {
  return DepthCamera(
      {.width_px = 320, .height_px = 240, .fx_px = 262.5, .fy_px = 262.5, .cx_px = 159.5, .cy_px = 119.5});
}

std::size_t points_within(const Cloud<float>& frame, const Eigen::Vector3d& centre, double radius_m) {
  std::size_t n = 0;
  for (const auto& p : frame) n += p.allFinite() && (p.cast<double>() - centre).norm() <= radius_m;
  return n;
}

}  // namespace

TEST_CASE("a rotated mount turns the tip and the rod about the joint") {
  SimAntenna::Settings s;
  s.rotation_in_camera = Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const World w = ground_only();
  const SimAntenna antenna(w, camera_at_bumper(), s);
  // Straight ahead in A is +z; turned 30 degrees about y it points (sin 30, 0, cos 30) in C.
  const Eigen::Vector3d tip = antenna.tip_in_camera({0, 0, 0.5});
  CHECK(tip.x() == doctest::Approx(0.05 + 0.5 * 0.5));
  CHECK(tip.y() == doctest::Approx(0.10));
  CHECK(tip.z() == doctest::Approx(0.5 * std::cos(30 * kDeg)));
}

TEST_CASE("a frame shows the tip where the last move left it, and not where it was before") {
  const World w = ground_only();
  const DepthCamera camera = half_vga();
  CalibrationRig rig(w, camera, camera_at_bumper());
  const JointTarget a{-10 * kDeg, 0, 0.6}, b{10 * kDeg, 5 * kDeg, 0.7};
  REQUIRE(rig.move_to(a).status == MoveStatus::Reached);
  const Cloud<float> at_a = rig.capture();
  REQUIRE(rig.move_to(b).status == MoveStatus::Reached);
  const Cloud<float> at_b = rig.capture();
  const Eigen::Vector3d tip_a = rig.antenna().tip_in_camera(a), tip_b = rig.antenna().tip_in_camera(b);
  // The visible cap of a 2 cm ball at 0.6-0.7 m covers some 60 pixels of a half-VGA frame; nothing else is near.
  CHECK(points_within(at_a, tip_a, 0.03) > 20);
  CHECK(points_within(at_a, tip_b, 0.03) == 0);
  CHECK(points_within(at_b, tip_b, 0.03) > 20);
  CHECK(points_within(at_b, tip_a, 0.03) == 0);
  CHECK(rig.frames() == 2);
}

TEST_CASE("the babbling calibration recovers a mount shifted by 2 cm and turned by 2 degrees") {
  SimAntenna::Settings truth;
  truth.joint_in_camera_m += Eigen::Vector3d(0.02, -0.01, 0.015).normalized() * 0.02;
  truth.rotation_in_camera = Eigen::AngleAxisd(2 * kDeg, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  const World w = ground_only();
  const DepthCamera camera = half_vga();
  CalibrationRig rig(w, camera, camera_at_bumper(), {.antenna = truth});

  Calibrator<float> calibrator({.park_pose = JointTarget{std::numbers::pi / 2, 0, 0.05}});
  const auto poses =
      babbling_poses(rig.kinematics(), {.pan_steps = 3, .tilt_steps = 3, .extension_shares = {0.55, 0.8}});
  const CalibrationResult result = calibrator.calibrate(rig, rig, rig.kinematics(), poses);
  REQUIRE(result.ok());
  CHECK(result.count(PoseOutcome::Used) >= poses.size() - 2);

  const Eigen::Isometry3d expected = rig.T_antenna_camera();  // built from the test's perturbed mount
  const double translation_error_m = (result.T_antenna_camera.translation() - expected.translation()).norm();
  const double rotation_error_deg =
      Eigen::AngleAxisd(result.T_antenna_camera.linear().transpose() * expected.linear()).angle() / kDeg;
  CAPTURE(translation_error_m);
  CAPTURE(rotation_error_deg);
  CHECK(translation_error_m < 0.004);
  CHECK(rotation_error_deg < 0.5);
  // The nominal mount would be 2 cm and 2 degrees off: the fit found the perturbation, not the default.
  const Eigen::Isometry3d nominal = SimAntenna(w, camera_at_bumper()).T_camera_antenna().inverse();
  CHECK((result.T_antenna_camera.translation() - nominal.translation()).norm() > 0.015);
}

TEST_CASE("the rig and the mount refuse settings they cannot honour") {
  const World w = ground_only();
  const DepthCamera camera = half_vga();
  SimAntenna::Settings sheared;
  sheared.rotation_in_camera(0, 1) = 0.1;
  CHECK_THROWS_AS(SimAntenna(w, camera_at_bumper(), sheared), InvalidArgument);
  SimAntenna::Settings mirrored;
  mirrored.rotation_in_camera(0, 0) = -1;
  CHECK_THROWS_AS(SimAntenna(w, camera_at_bumper(), mirrored), InvalidArgument);
  CHECK_THROWS_AS(CalibrationRig(w, camera, camera_at_bumper(), {.rod_radius_m = 0.02}), InvalidArgument);
  CHECK_THROWS_AS(CalibrationRig(w, camera, camera_at_bumper(), {.rod_radius_m = -1}), InvalidArgument);
}
