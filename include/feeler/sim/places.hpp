// Places a robot works in, for experiments where it is moved to a new place: each has its own sensor, its own
// families of objects and its own meaning of a tree's edge (foliage to brush through in one place, a trunk just
// behind it in another), so a memory learned in one place is partly wrong in the next.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/sim/depth_camera.hpp"
#include "feeler/sim/detail/rng.hpp"
#include "feeler/sim/lidar.hpp"
#include "feeler/sim/object_kind.hpp"
#include "feeler/sim/views.hpp"

namespace feeler::sim {

/// A place's sensor: the robot's depth camera (the paper's setting) or a LiDAR.
using PlaceSensor = std::variant<DepthCamera::Settings, LidarSettings>;

/// One place: its sensor, the kinds met there with their relative frequencies, and what a tree's edge is there.
struct Place {
  std::string name;
  PlaceSensor sensor;
  /// Where a LiDAR place puts its objects (lidar_view); unused with the depth camera, whose scenes stand the
  /// object within the antenna's reach.
  LidarViewSettings views{};
  std::vector<std::pair<ObjectKind, double>> kinds;  ///< relative frequencies, each > 0; holds tree_edge
  /// The tree's edge here: FoliageEdge (the trunk stands clear of the path: traversable) or FoliageOverTrunk (the
  /// trunk just behind the foliage: not traversable). The same low foliage faces the sensor either way.
  ObjectKind tree_edge = ObjectKind::FoliageEdge;
  std::size_t instances_per_kind = 4;  ///< distinct objects of each kind in the place, met again and again
  std::uint64_t seed_base = 0;         ///< object seeds of the place start here, so two places share no object
};

/// Throws InvalidArgument when `p` cannot be drawn from.
inline void validate(const Place& p) {
  const char* where = "sim::Place";
  FEELER_CHECK(!p.name.empty(), where, "a place needs a name");
  FEELER_CHECK(!p.kinds.empty(), where, "a place needs at least one kind");
  bool has_tree = false;
  for (const auto& [kind, weight] : p.kinds) {
    FEELER_CHECK(static_cast<std::size_t>(kind) < kAllObjectKinds.size(), where, "unknown ObjectKind");
    FEELER_CHECK(std::isfinite(weight) && weight > 0, where, "every kind's frequency must be finite and > 0");
    has_tree = has_tree || kind == p.tree_edge;
  }
  FEELER_CHECK(p.tree_edge == ObjectKind::FoliageEdge || p.tree_edge == ObjectKind::FoliageOverTrunk, where,
               "tree_edge must be FoliageEdge or FoliageOverTrunk");
  FEELER_CHECK(has_tree, where, "the tree's edge must be one of the place's kinds");
  FEELER_CHECK(p.instances_per_kind > 0, where, "instances_per_kind must be positive");
  if (const auto* lidar = std::get_if<LidarSettings>(&p.sensor)) lidar->validate();
  if (const auto* camera = std::get_if<DepthCamera::Settings>(&p.sensor)) (void)DepthCamera(*camera);
}

/// One meeting with an object: its kind, the object (the same seed is the same object) and the approach.
struct Encounter {
  ObjectKind kind = ObjectKind::Wall;
  std::uint64_t object_seed = 0;
  std::uint64_t view_seed = 0;
  bool traversable = false;  ///< the ground truth, is_traversable(kind)
};

/// `count` encounters in place `p`, in a seeded order: each kind drawn by its frequency, one of the place's
/// instances of it, a fresh approach. Deterministic in (p, count, seed).
inline std::vector<Encounter> encounters(const Place& p, std::size_t count, std::uint64_t seed) {
  validate(p);
  double total = 0;
  for (const auto& k : p.kinds) total += k.second;
  detail::Rng rng = detail::Rng::derived(seed, 0x9C1Au);
  std::vector<Encounter> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    double x = rng.uniform(0, total);
    std::size_t k = 0;
    while (k + 1 < p.kinds.size() && x >= p.kinds[k].second) x -= p.kinds[k++].second;
    const ObjectKind kind = p.kinds[k].first;
    const std::uint64_t instance = rng.below(p.instances_per_kind);
    out.push_back(
        {kind, p.seed_base + 1000 * static_cast<std::uint64_t>(kind) + instance, rng.next(), is_traversable(kind)});
  }
  return out;
}

/// A garden, the paper's robot and setting: its depth camera at bumper height, shrubs, plants, grass, rocks,
/// walls and logs; its trees stand free, so their low foliage is brushed through.
inline Place garden() {
  using K = ObjectKind;
  return {"garden",
          DepthCamera::Settings{},
          {},
          {{K::Shrub, 2},
           {K::SmallShrub, 1},
           {K::TallPlants, 1},
           {K::GrassPatch, 1},
           {K::Rock, 1},
           {K::Wall, 1},
           {K::VerticalLogs, 1},
           {K::FoliageEdge, 2}},
          K::FoliageEdge,
          4,
          1'000'000};
}

/// An orchard: a VLP-16 on the robot 0.6 m up, objects 2-10 m away; rows of trunks, posts and wire fences with
/// grass between them; the trees are planted close, so behind their low foliage is the trunk.
inline Place orchard() {
  using K = ObjectKind;
  LidarSettings lidar = LidarSettings::vlp16();
  lidar.mounting_height_m = 0.6;
  LidarViewSettings views;
  views.min_range_m = 2, views.max_range_m = 10;
  return {"orchard",
          lidar,
          views,
          {{K::Trunk, 2}, {K::Pole, 1}, {K::Fence, 1}, {K::GrassPatch, 2}, {K::TallPlant, 1}, {K::FoliageOverTrunk, 3}},
          K::FoliageOverTrunk,
          4,
          2'000'000};
}

/// A roadside verge: the fitted Livox on a robot (LidarSettings::livox_mid40_robot), objects 3-15 m away, seen
/// obliquely along the way; hedges, grass, parked cars, walls, poles and fences; the verge's trees overhang it,
/// their trunks clear of the path.
inline Place roadside() {
  using K = ObjectKind;
  LidarViewSettings views;
  views.min_range_m = 3, views.max_range_m = 15, views.extra_yaw_deg = 45;
  return {"roadside",
          LidarSettings::livox_mid40_robot(),
          views,
          {{K::Hedge, 2},
           {K::GrassPatch, 1},
           {K::CarBody, 2},
           {K::Wall, 1},
           {K::Pole, 1},
           {K::Fence, 1},
           {K::FoliageEdge, 2}},
          K::FoliageEdge,
          4,
          3'000'000};
}

/// The three places, in this order: garden, orchard, roadside.
inline std::vector<Place> places() { return {garden(), orchard(), roadside()}; }

}  // namespace feeler::sim
