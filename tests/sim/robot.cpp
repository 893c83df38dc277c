// The simulated robot: stuck at rigid and dense-bendable primitives, drives through sparse vegetation.
#include <doctest/doctest.h>

#include <cmath>

#include "feeler/sim/robot.hpp"
#include "feeler/sim/scene.hpp"

using namespace feeler::sim;

namespace {

World wall_at(double z_m, Material m) {
  World w;
  w.add(make_ground());
  w.add({Box{{0, -0.3, z_m + 0.05}, Eigen::Matrix3d::Identity(), {1.0, 0.3, 0.05}}, m});
  return w;
}

double drive(SimRobot& robot, double distance_m) {
  double moved = 0;
  while (moved < distance_m - 1e-9 && !robot.stuck()) moved += robot.step().advanced_m;
  return moved;
}

}  // namespace

TEST_CASE("a rigid wall stops the robot at contact; the camera moves with it") {
  const World w = wall_at(1.03, Material::Rigid);
  SimRobot robot(w);
  const double moved = drive(robot, 3.0);
  CHECK(robot.stuck());
  CHECK(moved == doctest::Approx(1.03));
  CHECK(robot.travelled_m() == doctest::Approx(1.03));
  const Eigen::Vector3d cam = robot.T_world_camera().translation();
  CHECK((cam - Eigen::Vector3d(0, -0.3, 1.03)).norm() < 1e-9);
  const StepResult again = robot.step();  // stays stuck
  CHECK(again.stuck);
  CHECK(again.advanced_m == doctest::Approx(0.0));
  REQUIRE(again.blocker.has_value());
  CHECK(*again.blocker == 1u);
}

TEST_CASE("bendable walls are driven through, dense-bendable ones are not") {
  {
    const World w = wall_at(0.5, Material::Bendable);
    SimRobot robot(w);
    CHECK(drive(robot, 2.0) == doctest::Approx(2.0));
    CHECK_FALSE(robot.stuck());
  }
  {
    const World w = wall_at(0.5, Material::DenseBendable);
    SimRobot robot(w);
    drive(robot, 2.0);
    CHECK(robot.stuck());
    CHECK(robot.travelled_m() == doctest::Approx(0.5));
  }
}

TEST_CASE("obstacles beside or above the footprint do not stop the robot") {
  World w;
  w.add({Box{{0.5, -0.3, 1.0}, Eigen::Matrix3d::Identity(), {0.3, 0.3, 0.05}}, Material::Rigid});  // 0.2 m aside
  w.add({Box{{0, -0.9, 1.5}, Eigen::Matrix3d::Identity(), {0.3, 0.2, 0.05}}, Material::Rigid});    // above 0.7 m
  SimRobot robot(w);
  CHECK(drive(robot, 2.0) == doctest::Approx(2.0));
  // Turned 90 degrees to the right, the robot now meets the first box.
  SimRobot turned(w, RobotPose{0, 1.0, 1.5707963267948966}, SimRobot::Settings{});
  drive(turned, 2.0);
  CHECK(turned.stuck());
  CHECK(turned.travelled_m() == doctest::Approx(0.2));
}

TEST_CASE("in scenes: stuck in rigid and dense objects, through sparse vegetation") {
  for (ObjectKind kind : kAllObjectKinds) {
    CAPTURE(std::string(to_string(kind)));
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const Scene scene = make_scene(kind, seed);
      SimRobot robot(scene.world);
      drive(robot, 2.5);
      CHECK(robot.stuck() == !is_traversable(kind));
    }
  }
  // Table III A-2: through the shrub patch, then stopped by the wall behind it.
  const Scene a2 = make_scene(ObjectKind::ShrubPatch, 1, Backdrop::Wall);
  SimRobot robot(a2.world);
  drive(robot, 5.0);
  CHECK(robot.stuck());
  CHECK(robot.pose().z_m > a2.object.bounds().max.z());
}

TEST_CASE("robot settings are validated") {
  const World w;
  SimRobot::Settings s;
  s.step_m = 0;
  CHECK_THROWS_AS(SimRobot(w, RobotPose{}, s), feeler::InvalidArgument);
  SimRobot robot(w);
  CHECK_THROWS_AS(robot.step(-1.0), feeler::InvalidArgument);
}
