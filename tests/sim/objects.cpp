// Object generators and scenes: deterministic per seed, different across seeds, modest primitive
// counts, ground truth consistent with materials, and every kind visible within the antenna's reach.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "feeler/sim/antenna.hpp"
#include "feeler/sim/depth_camera.hpp"
#include "feeler/sim/scene.hpp"

using namespace feeler::sim;

namespace {

bool same_bodies(const SimObject& a, const SimObject& b) {
  if (a.bodies.size() != b.bodies.size()) return false;
  for (std::size_t i = 0; i < a.bodies.size(); ++i) {
    const Aabb x = bounds(a.bodies[i].shape), y = bounds(b.bodies[i].shape);
    if (x.min != y.min || x.max != y.max || a.bodies[i].material != b.bodies[i].material) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("generators are deterministic per seed and differ across seeds") {
  for (ObjectKind kind : kAllObjectKinds) {
    CAPTURE(std::string(to_string(kind)));
    CHECK(same_bodies(make_object(kind, 5), make_object(kind, 5)));
    std::set<double> widths;
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      const Aabb box = make_object(kind, seed).bounds();
      widths.insert(box.max.x() - box.min.x());
    }
    CHECK(widths.size() == 6);  // size or pose changes with every seed
  }
  // Different kinds with one seed are different objects.
  CHECK_FALSE(same_bodies(make_object(ObjectKind::Shrub, 1), make_object(ObjectKind::SmallShrub, 1)));
}

TEST_CASE("placement moves the object; materials match the ground truth") {
  const SimObject at0 = make_object(ObjectKind::Rock, 3);
  const SimObject moved = make_object(ObjectKind::Rock, 3, {0.5, 1.0, 0});
  CHECK((moved.bounds().min - at0.bounds().min - Eigen::Vector3d(0.5, 0, 1.0)).norm() < 1e-9);
  for (ObjectKind kind : kAllObjectKinds) {
    CAPTURE(std::string(to_string(kind)));
    const SimObject obj = make_object(kind, 11);
    CHECK(obj.traversable == is_traversable(kind));
    CHECK(!obj.bodies.empty());
    CHECK(obj.bodies.size() <= 200u);
    int blocking_robot = 0;
    for (const auto& b : obj.bodies) blocking_robot += blocks_robot(b.material) ? 1 : 0;
    CHECK((blocking_robot == 0) == obj.traversable);
    // Stands on the ground: touches it (y = 0) and is at most partly buried (rocks sink a little).
    CHECK(obj.bounds().max.y() >= -1e-9);
    CHECK(obj.bounds().max.y() <= 0.15);
  }
}

TEST_CASE("scenes: the object stands within reach, optionally with a wall behind") {
  const SceneSettings defaults;
  for (ObjectKind kind : kAllObjectKinds) {
    CAPTURE(std::string(to_string(kind)));
    const Scene open = make_scene(kind, 4);
    const Aabb box = open.object.bounds();
    if (static_cast<unsigned>(kind) < static_cast<unsigned>(ObjectKind::Fence)) {  // the paper's: nearest point
      CHECK(box.min.z() >= defaults.front_min_m - 1e-9);
      CHECK(box.min.z() <= defaults.front_max_m + 1e-9);
    } else {  // met head-on: the surface straight ahead is at the drawn distance, a turned corner may be nearer
      double ahead = 1e300;
      for (double h : {0.05, 0.15, 0.3, 0.5})
        for (double x : {-0.2, 0.0, 0.2})
          for (const auto& b : open.object.bodies)
            if (const auto t = intersect(Ray{{x, -h, 0}, {0, 0, 1}}, b.shape)) ahead = std::min(ahead, *t);
      CHECK(ahead >= defaults.front_min_m - defaults.lateral_max_m - 1e-9);
      // Up to 0.3 m more where the rays pass between sparse blades and leaves to the ones behind.
      CHECK(ahead <= defaults.front_max_m + defaults.lateral_max_m + (is_traversable(kind) ? 0.3 : 1e-9));
      CHECK(box.min.z() > 0);
    }
    CHECK(open.world.bodies.size() == open.object.bodies.size() + 1);  // + ground
    CHECK(open.T_world_camera.translation().y() == doctest::Approx(-0.3));
    const Scene walled = make_scene(kind, 4, Backdrop::Wall);
    REQUIRE(walled.world.bodies.size() == open.world.bodies.size() + 1);
    CHECK(bounds(walled.world.bodies.back().shape).min.z() >= box.max.z() + defaults.wall_gap_m - 1e-9);
  }
}

TEST_CASE("every kind renders a non-empty object within the antenna's reach") {
  const DepthCamera camera;
  for (ObjectKind kind : kAllObjectKinds) {
    CAPTURE(std::string(to_string(kind)));
    const Scene scene = make_scene(kind, 8);
    const SimAntenna antenna(scene.world, scene.T_world_camera);
    const auto cloud = camera.render(scene.world, scene.T_world_camera, 8);
    const Eigen::Vector3d joint = antenna.T_camera_antenna().translation();
    const double reach = antenna.kinematics().settings().extension_max_m;
    int object_points = 0;
    for (const auto& p : cloud) {
      if (!std::isfinite(p.z())) continue;
      const double height = 0.3 - p.y();  // level camera 0.3 m above the ground
      if (height > 0.03 && (p.cast<double>() - joint).norm() <= reach) ++object_points;
    }
    CHECK(object_points > 2000);
  }
}

TEST_CASE("scene settings are validated") {
  SceneSettings s;
  s.front_min_m = 1.0;
  s.front_max_m = 0.5;
  CHECK_THROWS_AS(make_scene(ObjectKind::Wall, 1, Backdrop::Open, s), feeler::InvalidArgument);
}

TEST_CASE("bad bodies and kinds are rejected with a clear error") {
  World w;
  CHECK_THROWS_AS(w.add({Ellipsoid{{0, 0, 1}, Eigen::Matrix3d::Identity(), {0.1, 0, 0.1}}}), feeler::InvalidArgument);
  CHECK_THROWS_AS(w.add({Cylinder{{0, 0, 1}, {0, 2, 0}, 0.1, 0.5}}), feeler::InvalidArgument);  // axis not unit
  CHECK_THROWS_AS(w.add({Box{{0, 0, 1}, 2 * Eigen::Matrix3d::Identity(), {0.1, 0.1, 0.1}}}), feeler::InvalidArgument);
  CHECK_THROWS_AS(w.add({Plane{{0, std::nan(""), 0}, {0, -1, 0}}}), feeler::InvalidArgument);
  CHECK(w.bodies.empty());
  w.add(make_ground());
  CHECK(w.bodies.size() == 1);
  CHECK_THROWS_AS(make_object(static_cast<ObjectKind>(200), 1), feeler::InvalidArgument);
  CHECK_THROWS_AS(make_object(ObjectKind::Rock, 1, {std::nan(""), 0, 0}), feeler::InvalidArgument);
}
