// Simulated LiDAR segments cut as the real development segments are cut (../shared/data/real-lidar's
// make_segments.py: a 1 m wide, 1 m deep, 0.7 m tall box along the sensor's ray, written as if the object stood
// 0.3-1.0 m ahead), from three simulated sites that mirror that set's three: its sensors as fitted presets, its
// ranges per label, its mix of kinds and how far from face on it sees its walls and fences. feeler_sim_segments
// --like-real writes them; docs/descriptors.md "The simulator as a proxy" compares them with the real ones.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/random.hpp"
#include "feeler/sim/lidar.hpp"
#include "feeler/sim/object_kind.hpp"
#include "feeler/sim/views.hpp"

namespace feeler_examples {

/// The box a segment is cut with and the frame it is written in (make_segments.py's constants).
struct CutSettings {
  double half_width_m = 0.5;  ///< across the ray, either side of the seed's local centroid
  double depth_m = 1.0;       ///< along the ray from the object's front (2nd percentile)
  double min_height_m = -0.05, max_height_m = 0.7;
  double seed_reach_m = 0.375;  ///< the seed's local centroid: points this far across (3 x 3 cells)
  std::size_t min_points = 20;
  double min_vertical_span_m = 0.10;            ///< 95th minus 5th percentile of the heights
  double front_min_m = 0.3, front_max_m = 1.0;  ///< where the front is written, drawn per segment
  double sensor_height_m = 0.3;                 ///< the written frame's ground is at y = +this
};

/// Cuts `segment` (one object's returns in the levelled ground frame, the sensor above the origin) with a box
/// around a seeded seed point, and writes it in the development set's frame: x across (right), y down with the
/// ground at +sensor_height_m, z along the ray from 0.3-1.0 m ahead. Empty when the cut keeps too little.
inline feeler::Cloud<float> cut_like_real(const feeler::Cloud<float>& segment, std::uint64_t seed,
                                          const CutSettings& c = {}) {
  feeler::Cloud<float> out;
  if (segment.empty()) return out;
  feeler::SplitMix64 rng(seed);
  const auto& s = segment[rng.below(segment.size())];
  // The seed's local centroid, and the ray through it.
  double cx = 0, cz = 0, m = 0;
  for (const auto& p : segment)
    if (std::hypot(p.x() - s.x(), p.z() - s.z()) <= c.seed_reach_m) cx += p.x(), cz += p.z(), ++m;
  cx /= m, cz /= m;
  const double r = std::hypot(cx, cz), ux = cx / r, uz = cz / r;
  const auto across = [&](const feeler::Point3<float>& p) { return uz * p.x() - ux * p.z(); };
  const auto along = [&](const feeler::Point3<float>& p) { return ux * p.x() + uz * p.z(); };
  const double centre = uz * cx - ux * cz;
  std::vector<std::pair<double, feeler::Point3<float>>> box;  // (along, point) within the box across and in height
  for (const auto& p : segment) {
    const double h = -p.y();
    if (std::abs(across(p) - centre) <= c.half_width_m && h >= c.min_height_m && h <= c.max_height_m)
      box.push_back({along(p), p});
  }
  if (box.empty()) return out;
  std::vector<double> fronts;
  for (const auto& b : box) fronts.push_back(b.first);
  std::sort(fronts.begin(), fronts.end());
  const double front = fronts[static_cast<std::size_t>(std::lround(0.02 * static_cast<double>(fronts.size() - 1)))];
  const double written_front = rng.uniform(c.front_min_m, c.front_max_m);
  std::vector<double> heights;
  for (const auto& [a, p] : box) {
    if (a < front || a > front + c.depth_m) continue;
    out.push_back(feeler::Point3<float>(static_cast<float>(across(p) - centre),
                                        static_cast<float>(c.sensor_height_m + p.y()),
                                        static_cast<float>(a - front + written_front)));
    heights.push_back(-p.y());
  }
  std::sort(heights.begin(), heights.end());
  const auto pct = [&](double q) {
    return heights[static_cast<std::size_t>(std::lround(q * static_cast<double>(heights.size() - 1)))];
  };
  if (out.size() < c.min_points || pct(0.95) - pct(0.05) < c.min_vertical_span_m) out.clear();
  return out;
}

/// One simulated site: a sensor, the ranges each label was seen at, and the kinds with their counts.
struct SimSite {
  std::string name;
  feeler::sim::LidarSettings lidar;
  double traversable_range_m[2], obstacle_range_m[2];  ///< the real site's 10th to 90th percentile
  std::vector<std::pair<feeler::sim::ObjectKind, int>> kinds;
  double extra_yaw_deg = 60;  ///< objects along a road or a path are seen obliquely (LidarViewSettings)
  /// Walls and fences run along the way, so the sensor sees them far from face on: their further turn's size is
  /// drawn in [this, extra_yaw_deg] (LidarViewSettings::min_extra_yaw_deg). Fitted to the real site's median
  /// obstacle width and depth (docs/descriptors.md "The simulator as a proxy").
  double structure_min_yaw_deg = 0;
  /// The real site's median range per label (LidarViewSettings::median_range_m); 0: uniform between the
  /// percentiles.
  double traversable_median_m = 0, obstacle_median_m = 0;
};

/// The view settings of `kind` at `site`: its label's ranges and median, and the site's turns.
inline feeler::sim::LidarViewSettings view_settings(const SimSite& site, feeler::sim::ObjectKind kind) {
  using K = feeler::sim::ObjectKind;
  const bool traversable = feeler::sim::is_traversable(kind);
  const double* range = traversable ? site.traversable_range_m : site.obstacle_range_m;
  const bool structure = kind == K::Wall || kind == K::Fence || kind == K::MeshFence;
  return {.min_range_m = range[0],
          .max_range_m = range[1],
          .extra_yaw_deg = site.extra_yaw_deg,
          .min_extra_yaw_deg = structure ? site.structure_min_yaw_deg : 0,
          .median_range_m = traversable ? site.traversable_median_m : site.obstacle_median_m};
}

/// The development set's three sites (its index.csv: sensor, ranges, classes and counts of the core tier),
/// with the simulator's nearest kinds, by the statistics of docs/descriptors.md "The simulator as a proxy":
/// its vegetation (roadside hedges and bushes larger than the 1 m box) are hedges (the simulator's shrubs are
/// 0.3-0.5 m and give 20 returns at these ranges), clipped hedges at nuScenes (whose vegetation is smoother:
/// 0.06 m of roughness against the hedge's 0.11), its fences mesh fences (rougher than rigid rails, as the real
/// fences are: 0.03-0.04 m against the real 0.04-0.06 and the rails' 0.02), its "other structure" and "man-made"
/// walls, its trucks car bodies.
inline std::vector<SimSite> sim_sites() {
  using K = feeler::sim::ObjectKind;
  using L = feeler::sim::LidarSettings;
  return {
      {"sim-kitti",
       L::hdl64e_kitti(),
       {10.7, 16.1},
       {8.7, 22.8},
       {{K::Hedge, 30}, {K::CarBody, 6}, {K::MeshFence, 3}, {K::Wall, 9}, {K::Trunk, 6}},
       /*extra_yaw_deg=*/60,
       /*structure_min_yaw_deg=*/40,
       /*traversable_median_m=*/13.9,
       /*obstacle_median_m=*/19.8},
      {"sim-livox",
       L::livox_mid40_robot(),
       {22.5, 24.7},
       {7.5, 20.8},
       {{K::Hedge, 10}, {K::MeshFence, 27}, {K::Trunk, 13}, {K::Wall, 4}, {K::CarBody, 2}, {K::Pole, 2}},
       /*extra_yaw_deg=*/60,
       /*structure_min_yaw_deg=*/50,
       /*traversable_median_m=*/24.2,
       /*obstacle_median_m=*/12.8},
      {"sim-nuscenes",
       L::hdl32e_nuscenes(),
       {5.7, 9.1},
       {5.3, 14.4},
       {{K::ClippedHedge, 9}, {K::Wall, 60}, {K::CarBody, 22}},
       /*extra_yaw_deg=*/60,
       /*structure_min_yaw_deg=*/0,
       /*traversable_median_m=*/7.8,
       /*obstacle_median_m=*/10.0},
  };
}

}  // namespace feeler_examples
