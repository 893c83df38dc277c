#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>

#include "feeler/core/check.hpp"
#include "feeler/sim/objects.hpp"
#include "feeler/sim/places.hpp"
#include "feeler/sim/views.hpp"

using feeler::sim::DepthCamera;
using feeler::sim::LidarSettings;
using feeler::sim::make_object;
using feeler::sim::ObjectKind;
using feeler::sim::Place;

namespace {

std::set<ObjectKind> kinds_of(const Place& p) {
  std::set<ObjectKind> out;
  for (const auto& k : p.kinds) out.insert(k.first);
  return out;
}

}  // namespace

TEST_CASE("three places differ in sensor, in object families and in what a tree's edge is") {
  const auto all = feeler::sim::places();
  REQUIRE(all.size() == 3);
  for (const Place& p : all) CHECK_NOTHROW(validate(p));
  CHECK(all[0].name == "garden");
  CHECK(all[1].name == "orchard");
  CHECK(all[2].name == "roadside");
  // Sensors: the depth camera, a VLP-16, the fitted Livox.
  REQUIRE(std::holds_alternative<DepthCamera::Settings>(all[0].sensor));
  REQUIRE(std::holds_alternative<LidarSettings>(all[1].sensor));
  REQUIRE(std::holds_alternative<LidarSettings>(all[2].sensor));
  CHECK(std::get<LidarSettings>(all[1].sensor).model != std::get<LidarSettings>(all[2].sensor).model);
  // Families: each place holds a kind that each other place lacks.
  for (const Place& a : all)
    for (const Place& b : all) {
      if (&a == &b) continue;
      CAPTURE(a.name + " vs " + b.name);
      const auto ka = kinds_of(a), kb = kinds_of(b);
      CHECK(std::any_of(ka.begin(), ka.end(), [&](ObjectKind k) { return !kb.count(k); }));
    }
  // The tree's edge: brushed through in the garden and on the roadside, a trunk behind it in the orchard.
  CHECK(feeler::sim::is_traversable(all[0].tree_edge));
  CHECK_FALSE(feeler::sim::is_traversable(all[1].tree_edge));
  CHECK(feeler::sim::is_traversable(all[2].tree_edge));
}

TEST_CASE("a tree's edge: the same kind of foliage, with the trunk in the robot's path or without it") {
  const double robot_half_width = 0.35 / 2;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    CAPTURE(seed);
    const auto edge = make_object(ObjectKind::FoliageEdge, seed);
    const auto over = make_object(ObjectKind::FoliageOverTrunk, seed);
    CHECK(edge.traversable);
    CHECK_FALSE(over.traversable);
    for (const auto& b : edge.bodies) CHECK(b.material == feeler::sim::Material::Bendable);
    // The foliage's front (its nearest bendable body) and the trunk's nearest point along z.
    double foliage_front = std::numeric_limits<double>::infinity(), trunk_front = foliage_front;
    bool trunk_in_path = false;
    for (const auto& b : over.bodies) {
      const auto box = feeler::sim::bounds(b.shape);
      if (b.material == feeler::sim::Material::Rigid) {
        trunk_front = std::min(trunk_front, box.min.z());
        // The trunk stands on the ground and crosses the robot's path (x within its half width).
        if (box.max.y() >= -0.05 && box.min.x() < robot_half_width && box.max.x() > -robot_half_width)
          trunk_in_path = true;
      } else {
        foliage_front = std::min(foliage_front, box.min.z());
      }
    }
    CHECK(trunk_in_path);
    // Behind the foliage's front, within the antenna's metre: 0.2-0.35 m plus the yaw and the leaves' size.
    CHECK(trunk_front > foliage_front);
    CHECK(trunk_front - foliage_front < 0.8);
  }
}

TEST_CASE("a place's encounters are seeded, follow its frequencies and share no object with another place") {
  const Place orchard = feeler::sim::orchard();
  const auto a = feeler::sim::encounters(orchard, 6000, 7);
  const auto b = feeler::sim::encounters(orchard, 6000, 7);
  const auto c = feeler::sim::encounters(orchard, 6000, 8);
  REQUIRE(a.size() == 6000);
  bool same = true, differ = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    same = same && a[i].kind == b[i].kind && a[i].object_seed == b[i].object_seed && a[i].view_seed == b[i].view_seed;
    differ = differ || a[i].kind != c[i].kind || a[i].object_seed != c[i].object_seed;
  }
  CHECK(same);
  CHECK(differ);
  // Frequencies: each kind's count within 4 binomial standard deviations of its share.
  double total = 0;
  for (const auto& k : orchard.kinds) total += k.second;
  std::map<ObjectKind, int> count;
  std::map<ObjectKind, std::set<std::uint64_t>> instances;
  for (const auto& e : a) {
    ++count[e.kind];
    instances[e.kind].insert(e.object_seed);
    CHECK(e.traversable == feeler::sim::is_traversable(e.kind));
  }
  for (const auto& entry : orchard.kinds) {
    const ObjectKind kind = entry.first;  // not a structured binding: clang 14 cannot capture one (CAPTURE)
    const double weight = entry.second;
    CAPTURE(std::string(to_string(kind)));
    const double p = weight / total, n = static_cast<double>(a.size());
    CHECK(std::abs(count[kind] - n * p) < 4 * std::sqrt(n * p * (1 - p)));
    CHECK(instances[kind].size() == orchard.instances_per_kind);  // every instance met, no other
  }
  CHECK(count.size() == orchard.kinds.size());
  // No object seed is shared between two places.
  std::set<std::uint64_t> seen;
  std::size_t distinct = 0;
  for (const Place& p : feeler::sim::places()) {
    std::set<std::uint64_t> own;
    for (const auto& e : feeler::sim::encounters(p, 2000, 1)) own.insert(e.object_seed);
    distinct += own.size();
    seen.insert(own.begin(), own.end());
  }
  CHECK(seen.size() == distinct);
}

TEST_CASE("a LiDAR place's objects are seen at its ranges") {
  for (const Place& p : {feeler::sim::orchard(), feeler::sim::roadside()}) {
    CAPTURE(p.name);
    const auto& lidar = std::get<LidarSettings>(p.sensor);
    for (const auto& e : feeler::sim::encounters(p, 4, 3)) {
      const auto view = feeler::sim::lidar_view(e.kind, e.object_seed, e.view_seed, lidar, p.views);
      CHECK(view.range_m >= p.views.min_range_m - 1e-9);
      CHECK(view.range_m <= p.views.max_range_m + 1.5);  // the nearest point of an object drawn at most this far
      CHECK(view.object.traversable == e.traversable);
    }
  }
}

TEST_CASE("bad places are refused") {
  using feeler::InvalidArgument;
  Place p = feeler::sim::garden();
  p.name.clear();
  CHECK_THROWS_AS(validate(p), InvalidArgument);
  p = feeler::sim::garden();
  p.kinds.clear();
  CHECK_THROWS_AS(validate(p), InvalidArgument);
  p = feeler::sim::garden();
  p.kinds[0].second = 0;
  CHECK_THROWS_AS(validate(p), InvalidArgument);
  p.kinds[0].second = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(validate(p), InvalidArgument);
  p = feeler::sim::garden();
  p.tree_edge = ObjectKind::FoliageOverTrunk;  // not among the garden's kinds
  CHECK_THROWS_AS(validate(p), InvalidArgument);
  p.tree_edge = ObjectKind::Wall;  // not a tree's edge
  CHECK_THROWS_AS(validate(p), InvalidArgument);
  p = feeler::sim::garden();
  p.instances_per_kind = 0;
  CHECK_THROWS_AS(validate(p), InvalidArgument);
  CHECK_THROWS_AS(feeler::sim::encounters(p, 1, 0), InvalidArgument);
  p = feeler::sim::orchard();
  std::get<LidarSettings>(p.sensor).elevations_deg.clear();
  CHECK_THROWS_AS(validate(p), InvalidArgument);
  p = feeler::sim::garden();
  std::get<DepthCamera::Settings>(p.sensor).width_px = 0;
  CHECK_THROWS_AS(validate(p), InvalidArgument);
}

TEST_CASE("a tree's edge, the hedges and a mesh fence are the same objects whichever compiler built them") {
  // A digest of the bodies' bounds for seeds 0-3, recorded with g++ 12. The tree edge's draws were once function
  // arguments, whose order is unspecified: clang 14 built other twigs and another trunk (-301.9 and -233.3).
  const auto digest = [](ObjectKind kind) {
    double h = 0;
    for (std::uint64_t seed = 0; seed < 4; ++seed)
      for (const auto& b : make_object(kind, seed).bodies) {
        const auto box = feeler::sim::bounds(b.shape);
        h = h * 1.000001 + box.min.x() * 3 + box.max.y() * 7 + box.max.z() * 11 + box.min.z();
      }
    return h;
  };
  CHECK(digest(ObjectKind::FoliageEdge) == doctest::Approx(-275.318205616).epsilon(1e-9));
  CHECK(digest(ObjectKind::FoliageOverTrunk) == doctest::Approx(-238.118836767).epsilon(1e-9));
  CHECK(digest(ObjectKind::MeshFence) == doctest::Approx(-367.426630275).epsilon(1e-9));
  CHECK(digest(ObjectKind::ClippedHedge) == doctest::Approx(-984.132827254).epsilon(1e-9));
  CHECK(digest(ObjectKind::Hedge) == doctest::Approx(32.0989211447).epsilon(1e-9));
}
