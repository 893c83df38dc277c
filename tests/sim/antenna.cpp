// The simulated antenna: Blocked by rigid primitives at the right extension, never by bendable
// ones or the ground; Fault outside the limits; it models the AntennaDriver concept.
#include <doctest/doctest.h>

#include <algorithm>

#include <cmath>

#include "feeler/sim/antenna.hpp"
#include "feeler/sim/scene.hpp"
#include "support/sim_fixtures.hpp"

using feeler::AntennaDriver;
using feeler::IkResult;
using feeler::InvalidArgument;
using feeler::JointTarget;
using feeler::MoveResult;
using feeler::MoveStatus;
using namespace feeler::sim;
using feeler::test::kIdentity;

namespace {

// World frame = camera frame here (identity pose), so the joint sits at (0.05, 0.10, 0).
World slab(Material m) {
  World w;
  w.add({Box{{0.05, 0.10, 0.55}, Eigen::Matrix3d::Identity(), {0.5, 0.5, 0.05}}, m});
  return w;
}

}  // namespace

static_assert(AntennaDriver<SimAntenna>);

TEST_CASE("a rigid slab blocks the antenna where the slab begins") {
  const World w = slab(Material::Rigid);
  SimAntenna antenna(w, kIdentity, {.sweep = false});  // each rod at its target alone: the end-pose geometry
  const MoveResult r = antenna.move_to({0, 0, 0.9});
  CHECK(r.status == MoveStatus::Blocked);
  CHECK(r.blocked_at_extension_m == doctest::Approx(0.5));
  // Tilted 30 degrees: the slab face is crossed at 0.5 / cos(30 deg).
  const MoveResult tilted = antenna.move_to({0, 0.5235987755982988, 0.9});
  CHECK(tilted.status == MoveStatus::Blocked);
  CHECK(tilted.blocked_at_extension_m == doctest::Approx(0.5 / std::cos(0.5235987755982988)));
  CHECK(antenna.move_to({0, 0, 0.45}).status == MoveStatus::Reached);   // stops short of the slab
  CHECK(antenna.move_to({1.2, 0, 0.9}).status == MoveStatus::Reached);  // swings past its edge
  CHECK(antenna.moves() == 4);
}

TEST_CASE("bendable and dense-bendable primitives and the ground never block the antenna") {
  for (Material m : {Material::Bendable, Material::DenseBendable}) {
    const World w = slab(m);
    SimAntenna antenna(w, kIdentity);
    CHECK(antenna.move_to({0, 0, 0.9}).status == MoveStatus::Reached);
  }
  World ground;
  ground.add(make_ground());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().y() = -0.3;
  SimAntenna antenna(ground, T);
  CHECK(antenna.move_to({0, -1.2, 0.9}).status == MoveStatus::Reached);  // points into the ground
}

TEST_CASE("targets outside the joint or reach limits are a Fault, not a label") {
  const World w = slab(Material::Rigid);
  SimAntenna antenna(w, kIdentity);
  for (const JointTarget t : {JointTarget{0, 0, 1.2}, JointTarget{2.0, 0, 0.5}, JointTarget{0, -1.8, 0.5},
                              JointTarget{0, 0, 0.01}, JointTarget{std::nan(""), 0, 0.5}}) {
    const MoveResult r = antenna.move_to(t);
    CHECK(r.status == MoveStatus::Fault);
    CHECK_FALSE(r.message.empty());
  }
}

TEST_CASE("the camera pose moves the joint: the robot 0.2 m nearer blocks 0.2 m sooner") {
  const World w = slab(Material::Rigid);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = 0.2;
  SimAntenna antenna(w, kIdentity);
  antenna.set_camera_pose(T);
  CHECK(antenna.move_to({0, 0, 0.9}).blocked_at_extension_m == doctest::Approx(0.3));
}

TEST_CASE("tip geometry: forward kinematics through the mount, and a tip body in the world") {
  const World w;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(1, -0.3, 2);
  SimAntenna antenna(w, T);
  const JointTarget t{0.3, 0.2, 0.7};
  const Eigen::Vector3d expected =
      Eigen::Vector3d(0.05, 0.10, 0) +
      0.7 * Eigen::Vector3d(std::sin(0.3) * std::cos(0.2), -std::sin(0.2), std::cos(0.3) * std::cos(0.2));
  CHECK((antenna.tip_in_camera(t) - expected).norm() < 1e-12);
  const Body tip = antenna.tip_body(t);
  const auto& e = std::get<Ellipsoid>(tip.shape);
  CHECK((e.center - (T * expected)).norm() < 1e-12);
  CHECK(e.radii_m.x() == doctest::Approx(antenna.settings().tip_radius_m));
  CHECK((antenna.T_camera_antenna().translation() - Eigen::Vector3d(0.05, 0.10, 0)).norm() < 1e-12);
}

TEST_CASE("in scenes: probes at rigid parts block, probes into traversable objects reach") {
  for (ObjectKind kind : kAllObjectKinds) {
    CAPTURE(std::string(to_string(kind)));
    for (std::uint64_t seed : {1u, 2u}) {
      const Scene scene = make_scene(kind, seed);
      SimAntenna antenna(scene.world, scene.T_world_camera);
      const Eigen::Isometry3d T_antenna_world = (scene.T_world_camera * antenna.T_camera_antenna()).inverse();
      int blocked = 0, probes = 0;
      const Eigen::Vector3d joint_W = scene.T_world_camera * antenna.T_camera_antenna().translation();
      for (const Body& b : scene.object.bodies) {
        // The body's centre; else its centre at the joint's height (a tall pole); else a point 30% of the way
        // from the part nearest the joint to the centre (a car): the first the antenna reaches.
        const Aabb box = bounds(b.shape);
        const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
        const Eigen::Vector3d level(centre.x(), std::clamp(joint_W.y(), box.min.y(), box.max.y()), centre.z());
        const Eigen::Vector3d near = joint_W.cwiseMax(box.min).cwiseMin(box.max);
        IkResult ik;
        for (const Eigen::Vector3d& target : {centre, level, Eigen::Vector3d(near + 0.3 * (centre - near))}) {
          ik = antenna.kinematics().inverse(T_antenna_world * target);
          if (ik.ok()) break;
        }
        if (!ik.ok()) continue;
        ++probes;
        const MoveResult r = antenna.move_to(ik.target);
        REQUIRE(r.status != MoveStatus::Fault);
        if (r.status == MoveStatus::Blocked) ++blocked;
      }
      REQUIRE(probes > 0);
      const bool has_rigid = kind != ObjectKind::FlimsyCanes && !scene.object.traversable;
      if (has_rigid) {
        CHECK(blocked > 0);
      } else {
        CHECK(blocked == 0);
      }
    }
  }
}

namespace {

// A rigid vertical pole of 2 cm diameter, `distance` from the joint along pan angle `pan` (tilt 0).
World pole(double pan, double distance, Material m = Material::Rigid) {
  World w;
  const Eigen::Vector3d joint(0.05, 0.10, 0);
  const Eigen::Vector3d centre = joint + distance * Eigen::Vector3d(std::sin(pan), 0, std::cos(pan));
  w.add({Cylinder{centre, Eigen::Vector3d::UnitY(), 0.01, 0.5}, m});
  return w;
}

constexpr double kPoleDistance = 0.5;
const JointTarget kLeft{-0.3, 0, 0.8}, kRight{0.3, 0, 0.8};

}  // namespace

TEST_CASE("sweep: a 2 cm pole between two targets blocks the rod on its way, and where it stands") {
  const double half_width = std::asin(0.01 / kPoleDistance);  // the pole's angular half-width at the joint
  const double step = (kRight.pan_rad - kLeft.pan_rad) / std::ceil(0.8 * 0.6 / 0.01);  // tips 1 cm apart
  int blocked = 0, tried = 0;
  for (int k = -50; k <= 50; ++k) {
    const double at = 0.005 * k;
    const World w = pole(at, kPoleDistance);
    CAPTURE(at);
    SimAntenna end_pose_only(w, kIdentity, {.sweep = false});
    REQUIRE(end_pose_only.move_to(kLeft).status == MoveStatus::Reached);  // nothing blocks at either target
    REQUIRE(end_pose_only.move_to(kRight).status == MoveStatus::Reached);

    SimAntenna antenna(w, kIdentity);
    REQUIRE(antenna.move_to({kLeft.pan_rad, 0, 0.05}).status == MoveStatus::Reached);  // retracted: clear of it
    REQUIRE(antenna.move_to(kLeft).status == MoveStatus::Reached);
    const MoveResult r = antenna.move_to(kRight);
    ++tried;
    if (r.status != MoveStatus::Blocked) continue;
    ++blocked;
    REQUIRE(r.contact_joints);
    // The first pose whose rod touches the pole: at most one step past the pole's near edge.
    CHECK(r.contact_joints->pan_rad >= at - half_width - 1e-9);
    CHECK(r.contact_joints->pan_rad <= at - half_width + step + 1e-9);
    CHECK(r.contact_fraction == doctest::Approx((r.contact_joints->pan_rad - kLeft.pan_rad) / 0.6));
    CHECK(r.blocked_at_extension_m == doctest::Approx(kPoleDistance).epsilon(0.03));  // its near face
    CHECK(r.contact_joints->extension_m == r.blocked_at_extension_m);
  }
  CHECK(blocked == tried);
  CHECK(tried == 101);
}

TEST_CASE("sweep: a pole beyond the tip's reach, or a bendable one, lets the rod through") {
  for (const World& w : {pole(0, 0.9), pole(0, kPoleDistance, Material::Bendable)}) {
    SimAntenna antenna(w, kIdentity);
    CHECK(antenna.move_to(kLeft).status == MoveStatus::Reached);
    CHECK(antenna.move_to(kRight).status == MoveStatus::Reached);
    CHECK(antenna.joints().pan_rad == kRight.pan_rad);
  }
}

TEST_CASE("sweep: extending into a slab reports the share of the move made; the next move starts there") {
  const World w = slab(Material::Rigid);
  SimAntenna antenna(w, kIdentity);
  const MoveResult r = antenna.move_to({0, 0, 0.9});  // from the retracted 5 cm
  REQUIRE(r.status == MoveStatus::Blocked);
  CHECK(r.blocked_at_extension_m == doctest::Approx(0.5));
  CHECK(r.contact_fraction == doctest::Approx((0.5 - 0.05) / 0.85).epsilon(0.02));  // within a 1 cm step
  CHECK(antenna.joints().extension_m == doctest::Approx(0.5));
  CHECK(antenna.move_to({0, 0, 0.3}).status == MoveStatus::Reached);  // drawing back is free
  CHECK(antenna.joints().extension_m == 0.3);
  CHECK_THROWS_AS(SimAntenna(w, kIdentity, {.sweep_spacing_m = 0}), InvalidArgument);
}
