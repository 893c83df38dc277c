// The calibrator end to end against a scripted scene: a fake antenna whose tip ball and rod are
// rendered into noisy depth frames, with blocked, faulty, slipped and hidden poses and a passer-by.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "feeler/calibration/calibrator.hpp"
#include "support/synthetic_scene.hpp"

using feeler::AntennaKinematics;
using feeler::CalibrationStatus;
using feeler::Calibrator;
using feeler::JointTarget;
using feeler::PoseOutcome;
using namespace feeler::test;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

AntennaWorld make_world() {
  AntennaWorld w;
  w.scene.planes.push_back({Eigen::Vector3d(0, 1, 0), 0.50});  // ground, camera 0.5 m above it
  w.scene.planes.push_back({Eigen::Vector3d(0, 0, 1), 2.50});  // wall beyond the depth limit
  w.scene.boxes.push_back({{-0.6, 0.2, 1.0}, {-0.4, 0.5, 1.2}});
  // The antenna joint 8 cm right of, 10 cm below and 5 cm ahead of the camera, slightly turned.
  w.T_camera_antenna = Eigen::Translation3d(0.08, 0.10, 0.05) * Eigen::AngleAxisd(3 * kDeg, Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(-4 * kDeg, Eigen::Vector3d::UnitX()) *
                       Eigen::AngleAxisd(2 * kDeg, Eigen::Vector3d::UnitZ());
  return w;
}

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() / kDeg;
}

}  // namespace

TEST_CASE("calibrator recovers T_antenna_camera from a scripted babbling run") {
  AntennaWorld world = make_world();
  const AntennaKinematics kinematics;
  std::vector<JointTarget> poses = feeler::babbling_poses(kinematics);  // 45 poses
  REQUIRE(poses.size() == 45);
  poses.push_back({-80 * kDeg, 0, 0.5});  // the tip leaves the camera's view
  poses.push_back({2.0, 0, 0.5});         // beyond the pan limit
  FakeAntenna antenna{world,
                      poses,
                      {{3, Script::Blocked},
                       {10, Script::Fault},
                       {17, Script::Slipped},
                       {30, Script::Slipped},
                       {22, Script::Passerby}}};
  FakeCamera camera{world};

  Calibrator<float> calibrator({.park_pose = JointTarget{std::numbers::pi / 2, 0, 0.05}});
  const auto result = calibrator.calibrate(antenna, camera, kinematics, poses);
  REQUIRE(result.ok());
  CHECK(result.poses.size() == poses.size());
  CHECK(result.count(PoseOutcome::Blocked) == 1);
  CHECK(result.count(PoseOutcome::Fault) == 1);
  CHECK(result.poses[10].message == "scripted: encoder timeout");
  CHECK(result.poses[17].outcome == PoseOutcome::OutlierPair);
  CHECK(result.poses[30].outcome == PoseOutcome::OutlierPair);
  // A box-shaped passer-by next to the tip may out-vote it (a 2 cm sphere fits a box corner);
  // then the pair RANSAC must catch it. Either way it must not reach the transform.
  const PoseOutcome passerby = result.poses[22].outcome;
  CHECK((passerby == PoseOutcome::Used || passerby == PoseOutcome::OutlierPair));
  CHECK(result.count(PoseOutcome::OutlierPair) == 2 + (passerby == PoseOutcome::OutlierPair));
  CHECK(result.count(PoseOutcome::OutsideLimits) == 1);
  CHECK((result.poses[45].outcome == PoseOutcome::NoForeground || result.poses[45].outcome == PoseOutcome::NoTip));
  CHECK(result.count(PoseOutcome::Used) == 41 - (passerby == PoseOutcome::OutlierPair));  // 47 - 6 bad
  CHECK(antenna.moves == 1 + 46);  // park, then every pose within the limits
  CHECK(camera.frames == 3 + 44);  // background frames, then one per reached pose (46 - blocked - fault)

  const Eigen::Isometry3d truth = world.T_camera_antenna.inverse();
  CHECK((result.T_antenna_camera.translation() - truth.translation()).norm() < 0.002);
  CHECK(rotation_error_deg(result.T_antenna_camera, truth) < 0.2);
  CHECK(result.rms_m < 0.002);
  for (const auto& p : result.poses) {
    if (p.outcome != PoseOutcome::Used) continue;
    REQUIRE(p.tip_camera_m.has_value());
    REQUIRE(p.residual_m.has_value());
    CHECK(*p.residual_m < 0.005);
    CHECK(p.tip_radius_m == doctest::Approx(world.tip_radius_m));  // known radius
    // The sphere centre seen in C is the commanded tip point (the documented convention).
    CHECK((world.T_camera_antenna * p.tip_antenna_m - *p.tip_camera_m).norm() < 0.004);
  }
  CHECK(*result.poses[17].residual_m > 0.03);
}

TEST_CASE("calibrator reports too few tips when the antenna keeps faulting") {
  AntennaWorld world = make_world();
  world.camera = Camera{.width = 160, .height = 120, .fx = 131.25, .fy = 131.25, .cx = 79.5, .cy = 59.5};
  const AntennaKinematics kinematics;
  const std::vector<JointTarget> poses = {{0, 0, 0.5}, {0.1, 0, 0.6}, {-0.1, 0.1, 0.7}, {0.2, -0.1, 0.8}};
  FakeAntenna antenna{world, poses, {{0, Script::Fault}, {1, Script::Fault}, {2, Script::Blocked}}};
  FakeCamera camera{world};
  const auto result = Calibrator<float>().calibrate(antenna, camera, kinematics, poses);
  CHECK(result.status == CalibrationStatus::TooFewTips);
  CHECK_FALSE(result.ok());
  CHECK(result.T_antenna_camera.matrix() == Eigen::Matrix4d::Identity());
  CHECK(result.count(PoseOutcome::Fault) == 2);
  CHECK(result.count(PoseOutcome::Blocked) == 1);
}

TEST_CASE("calibrator settings are validated") {
  CHECK_THROWS_AS(Calibrator<float>({.background_frames = 0}), feeler::InvalidArgument);
  CHECK_THROWS_AS(Calibrator<float>({.tip = {.radius_min_m = 0.1f, .radius_max_m = 0.01f}}), feeler::InvalidArgument);
  CHECK_THROWS_AS(Calibrator<float>({.fit = {.min_pairs = 1}}), feeler::InvalidArgument);
}

TEST_CASE("the default babbling grid spans a volume inside the limits") {
  const AntennaKinematics kinematics;
  const auto poses = feeler::babbling_poses(kinematics);
  std::vector<Eigen::Vector3d> tips;
  for (const auto& p : poses) {
    CHECK(kinematics.within_limits(p));
    tips.push_back(AntennaKinematics::forward(p));
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& t : tips) mean += t;
  mean /= double(tips.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& t : tips) cov += (t - mean) * (t - mean).transpose();
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov / double(tips.size())).eigenvalues();
  CHECK(std::sqrt(ev[0]) > 0.05);  // at least 5 cm of spread along every axis
  CHECK_THROWS_AS(feeler::babbling_poses(kinematics, {.pan_steps = 0}), feeler::InvalidArgument);
}
