// Object generators and scenes: deterministic per seed, different across seeds, modest primitive
// counts, ground truth consistent with materials, and every kind visible within the antenna's reach.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <variant>
#include <vector>

#include "feeler/sim/antenna.hpp"
#include "feeler/sim/depth_camera.hpp"
#include "feeler/sim/scene.hpp"

using namespace feeler::sim;

namespace {

constexpr auto every_body = [](const Body&) { return true; };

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

TEST_CASE("a mesh fence: beams pass between its wires as often as the wires' width and pitch say") {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    CAPTURE(seed);
    const SimObject fence = make_object(ObjectKind::MeshFence, seed);
    World world;
    world.add(fence.bodies);
    // The wires are its thin rigid cylinders (the weeds' stems bend): their radius, the vertical ones' x, the
    // horizontal ones' axis.
    double r = 0;
    std::vector<double> xs;
    Eigen::Vector3d along = Eigen::Vector3d::UnitX();
    for (const auto& b : fence.bodies)
      if (const auto* c = std::get_if<Cylinder>(&b.shape); c && c->radius_m < 0.005 && b.material == Material::Rigid) {
        r = c->radius_m;
        if (std::abs(c->axis.y()) > 0.99)
          xs.push_back(c->center.x());
        else
          along = c->axis;
      }
    REQUIRE(xs.size() > 20);
    std::sort(xs.begin(), xs.end());
    // Seen straight along z, the vertical wires stand `across` apart (the mesh's pitch p times the cosine of the
    // yaw jitter's turn) and the horizontal ones p apart, each 2r wide: a beam passes with probability
    // (1 - 2r / across) (1 - 2r / p). Rays over whole periods of a window clear of the posts (x >= 0.1 m), the top
    // rail (above 1 m) and the weeds (below 0.7 m).
    const double across = (xs.back() - xs.front()) / static_cast<double>(xs.size() - 1);
    const double p = across / std::abs(along.x());
    CHECK(p >= 0.06 - 1e-9);  // the generator's pitch and wire radius
    CHECK(p <= 0.10 + 1e-9);
    CHECK(r >= 0.0015);
    CHECK(r <= 0.003);
    const double x_len = std::floor(0.8 / across) * across, h_len = std::floor(0.25 / p) * p;
    // A low-discrepancy (R2) sequence over the window: a grid's rows would fall in step with the wires.
    constexpr int rays = 50000;
    const double g = 1.32471795724474602596, a1 = 1 / g, a2 = 1 / (g * g);
    int hits = 0;
    for (int i = 0; i < rays; ++i) {
      const double x = 0.1 + x_len * std::fmod(0.5 + a1 * i, 1.0), h = 0.7 + h_len * std::fmod(0.5 + a2 * i, 1.0);
      hits += world.first_hit(Ray{{x, -h, -5}, {0, 0, 1}}, 0, 1e300, every_body).has_value();
    }
    const double expected = 1 - (1 - 2 * r / across) * (1 - 2 * r / p);
    CHECK(static_cast<double>(hits) / rays == doctest::Approx(expected).epsilon(0.01).scale(0));  // 1 percent
    CHECK(expected < 0.2);  // most thin rays pass through, yet the rigid mesh stops the robot (the scenes' test)
  }
}

TEST_CASE("a clipped hedge stops more beams than a hedge does, and nearer its face") {
  // Beams straight ahead, a column of 13 every 5 cm across the middle metre, 0.1-0.7 m up, over eight instances.
  // A column's face is its nearest hit (the yaw jitter turns the face about the vertical, so columns stand at
  // different depths); each hit lies some depth behind it.
  struct Stops {
    double share = 0, median_depth = 0;
  };
  const auto stops = [](ObjectKind kind) {
    int beams = 0;
    std::vector<double> depth;
    for (std::uint64_t seed = 0; seed < 8; ++seed) {
      World world;
      world.add(make_object(kind, seed).bodies);
      for (int column = 0; column <= 20; ++column) {
        std::vector<double> t;
        for (int row = 0; row <= 12; ++row, ++beams)
          if (const auto hit =
                  world.first_hit(Ray{{-0.5 + 0.05 * column, -0.1 - 0.05 * row, -5}, {0, 0, 1}}, 0, 1e300, every_body))
            t.push_back(hit->t);
        if (t.empty()) continue;
        const double face = *std::min_element(t.begin(), t.end());
        for (double d : t) depth.push_back(d - face);
      }
    }
    std::nth_element(depth.begin(), depth.begin() + depth.size() / 2, depth.end());
    return Stops{static_cast<double>(depth.size()) / beams, depth[depth.size() / 2]};
  };
  const Stops hedge = stops(ObjectKind::Hedge), clipped = stops(ObjectKind::ClippedHedge);
  // Measured: the hedge stops 32% of the beams, a median 0.127 m behind the face; the clipped hedge 59%, 0.081 m.
  CHECK(clipped.share > 1.5 * hedge.share);
  CHECK(clipped.median_depth < 0.8 * hedge.median_depth);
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
