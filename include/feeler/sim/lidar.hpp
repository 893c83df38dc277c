// A simulated spinning multi-ring LiDAR (Velodyne, Ouster): the sensors field robots carry beside or
// instead of the paper's Kinect. Rings come from explicit elevation angles; points are returned in the
// library's camera convention (x right, y down, z forward) of the sensor frame. A sensor that does not scan
// in rings (Livox's rosette) fires an explicit list of directions instead.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"
#include "feeler/sim/detail/rng.hpp"
#include "feeler/sim/ray.hpp"
#include "feeler/sim/world.hpp"

namespace feeler::sim {

struct LidarSettings {
  std::string model = "custom";
  /// One elevation per laser (ring), degrees, positive up; ring i of the scan is elevations_deg[i].
  std::vector<double> elevations_deg{};
  double azimuth_step_deg = 0.2;  ///< angle between two firings of a laser
  /// The horizontal sector scanned, degrees, 0 = straight ahead (+z), positive to the right (+x). A sector
  /// around the object keeps a simulation fast; [-180, 180) is the whole turn.
  double azimuth_min_deg = -180;
  double azimuth_max_deg = 180;
  double min_range_m = 0.5;
  double max_range_m = 100;
  double range_noise_m = 0.015;    ///< standard deviation of the range, along the ray
  double dropout = 0.05;           ///< probability that a return is lost (dark, wet or grazed surfaces)
  double mounting_height_m = 1.7;  ///< above the ground, for scenes built with lidar_pose()
  /// Firing directions {azimuth, elevation} in degrees, in firing order, for a sensor that does not scan in rings
  /// (rosette_directions): when given, they replace the rings and azimuth steps, and the sector keeps those
  /// whose azimuth lies in [azimuth_min_deg, azimuth_max_deg). Every return's ring is then 0.
  std::vector<std::array<double, 2>> directions_deg{};
  /// The beam's footprint: `footprint_rays` rays at the edge of a cone `beam_divergence_deg` wide (full angle),
  /// evenly round it from a seeded start, beside the centre ray (0: a thin ray, as before). The return is the
  /// nearest hit among them (a beam returns from the first surface anywhere in its footprint, so foliage a thin
  /// ray passes through still returns), and the hits within `echo_blend_m` behind it blend into one echo, the
  /// mean of their ranges: a mixed pixel where the beam straddles an edge and what is just behind it, and depth
  /// smoothed over the leaves a footprint covers (a pulse a few nanoseconds long does not resolve them).
  double beam_divergence_deg = 0;
  int footprint_rays = 0;
  double echo_blend_m = 0.5;

  /// Velodyne VLP-16: 16 rings from -15 to +15 degrees, 2 degrees apart; 0.2 degree steps at 10 Hz.
  static LidarSettings vlp16() {
    LidarSettings s;
    s.model = "VLP-16";
    for (int i = 0; i < 16; ++i) s.elevations_deg.push_back(-15.0 + 2.0 * i);
    s.azimuth_step_deg = 0.2;
    s.range_noise_m = 0.015;
    return s;
  }
  /// Velodyne HDL-64E: 32 upper lasers from +2 to -8.33 degrees (1/3 degree apart), 32 lower lasers from
  /// -8.83 to -24.33 degrees (1/2 degree apart); 0.17 degree steps at 10 Hz.
  static LidarSettings hdl64e() {
    LidarSettings s;
    s.model = "HDL-64E";
    for (int i = 0; i < 32; ++i) s.elevations_deg.push_back(2.0 - i / 3.0);
    for (int i = 0; i < 32; ++i) s.elevations_deg.push_back(-8.83 - 0.5 * i);
    s.azimuth_step_deg = 0.17;
    s.range_noise_m = 0.02;
    return s;
  }
  /// Ouster OS1-64: 64 rings evenly over 33.2 degrees (+16.6 to -16.6); 1024 columns per turn.
  static LidarSettings os1_64() {
    LidarSettings s;
    s.model = "OS1-64";
    for (int i = 0; i < 64; ++i) s.elevations_deg.push_back(16.6 - 33.2 * i / 63.0);
    s.azimuth_step_deg = 360.0 / 1024.0;
    s.range_noise_m = 0.015;
    return s;
  }
  /// Velodyne HDL-32E: 32 rings from +10.67 to -30.67 degrees, 1.33 degrees apart; 0.33 degree steps at 20 Hz.
  static LidarSettings hdl32e() {
    LidarSettings s;
    s.model = "HDL-32E";
    for (int i = 0; i < 32; ++i) s.elevations_deg.push_back(10.67 - 1.3333 * i);
    s.azimuth_step_deg = 0.33;
    s.range_noise_m = 0.02;
    return s;
  }
  /// Livox Mid-40: no rings; a rosette 38.4 degrees across (rosette_directions), 100,000 returns a second, one
  /// frame of 0.1 s; 2 cm range precision.
  static LidarSettings livox_mid40() {
    LidarSettings s;
    s.model = "Livox Mid-40";
    s.directions_deg = rosette_directions(38.4, 10000);
    s.elevations_deg = {0.0};  // unused by the pattern; kept so validate() holds for every preset
    s.range_noise_m = 0.02;
    s.min_range_m = 1.0;
    return s;
  }

  /// Sensors as the real labelled development segments saw them (docs/descriptors.md "The simulator as a
  /// proxy": mounting, beam footprint and noise from the data sheets and that set's per-segment statistics,
  /// never from accuracy). Each beam has a footprint of four edge rays. The HDL-64E on the KITTI car: 1.73 m
  /// up, 2 mrad divergence.
  static LidarSettings hdl64e_kitti() {
    LidarSettings s = hdl64e();
    s.model = "HDL-64E (KITTI)";
    s.mounting_height_m = 1.73;
    s.beam_divergence_deg = 0.11;
    s.footprint_rays = 4;
    return s;
  }
  /// The HDL-32E on the nuScenes car: 1.84 m up, 3 mrad divergence; its walls fit a plane to 3 mm over 15 cm
  /// (the segments' median), so 5 mm of range noise rather than the data sheet's 2 cm accuracy bound.
  static LidarSettings hdl32e_nuscenes() {
    LidarSettings s = hdl32e();
    s.model = "HDL-32E (nuScenes)";
    s.mounting_height_m = 1.84;
    s.beam_divergence_deg = 0.17;
    s.footprint_rays = 4;
    s.range_noise_m = 0.005;
    return s;
  }
  /// A Livox on a small ground robot, 0.9 m up: the set does not name the model; a Mid-40's rosette with 4,000
  /// returns a frame (its segments hold 2.5 times fewer points than 10,000 give), its beam 0.28 x 0.03 degrees
  /// taken as round.
  static LidarSettings livox_mid40_robot() {
    LidarSettings s = livox_mid40();
    s.model = "Livox (robot)";
    s.directions_deg = rosette_directions(38.4, 4000);
    s.mounting_height_m = 0.9;
    s.beam_divergence_deg = 0.28;
    s.footprint_rays = 4;
    return s;
  }

  /// The two-prism (Risley) rosette of a Livox sensor: `count` directions at even time steps of one frame,
  /// azimuth = R/2 (cos a + cos b), elevation = R/2 (sin a - sin b), a = 2 pi f1 t, b = 2 pi f2 t, R = `diameter_deg`
  /// / 2, with incommensurate prism rates f1 and f2 (turns per frame), so a frame never retraces itself.
  static std::vector<std::array<double, 2>> rosette_directions(double diameter_deg, std::size_t count,
                                                               double f1 = 377.3, double f2 = -251.1) {
    FEELER_CHECK(
        std::isfinite(diameter_deg) && diameter_deg > 0 && diameter_deg < 180 && count > 0 && count <= 10000000,
        "sim::LidarSettings::rosette_directions", "need a diameter in (0, 180) degrees and 1 to 1e7 directions");
    std::vector<std::array<double, 2>> d;
    d.reserve(count);
    const double r = diameter_deg / 4;  // each prism deflects by half the radius
    for (std::size_t i = 0; i < count; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(count);
      const double a = 2 * std::numbers::pi * f1 * t, b = 2 * std::numbers::pi * f2 * t;
      d.push_back({r * (std::cos(a) + std::cos(b)), r * (std::sin(a) - std::sin(b))});
    }
    return d;
  }

  void validate() const {
    const char* where = "sim::LidarSettings";
    FEELER_CHECK(!elevations_deg.empty(), where, "give at least one ring elevation");
    for (const auto& d : directions_deg)
      FEELER_CHECK(std::isfinite(d[0]) && std::isfinite(d[1]) && d[1] > -90 && d[1] < 90, where,
                   "directions_deg must be finite with elevations in (-90, 90) degrees");
    FEELER_CHECK(std::isfinite(beam_divergence_deg) && beam_divergence_deg >= 0 && beam_divergence_deg < 10, where,
                 "beam_divergence_deg must be in [0, 10)");
    FEELER_CHECK(footprint_rays >= 0 && footprint_rays <= 16, where, "footprint_rays must be in [0, 16]");
    FEELER_CHECK(std::isfinite(echo_blend_m) && echo_blend_m >= 0, where, "echo_blend_m must be >= 0");
    for (double e : elevations_deg)
      FEELER_CHECK(std::isfinite(e) && e > -90 && e < 90, where, "ring elevations must be in (-90, 90) degrees");
    FEELER_CHECK(std::isfinite(azimuth_step_deg) && azimuth_step_deg > 0.001, where,
                 "azimuth_step_deg must be > 0.001");
    FEELER_CHECK(std::isfinite(azimuth_min_deg) && std::isfinite(azimuth_max_deg) &&
                     azimuth_min_deg < azimuth_max_deg && azimuth_max_deg - azimuth_min_deg <= 360,
                 where, "need azimuth_min_deg < azimuth_max_deg, at most 360 degrees apart");
    FEELER_CHECK(min_range_m > 0 && min_range_m < max_range_m && std::isfinite(max_range_m), where,
                 "need 0 < min_range_m < max_range_m, finite");
    FEELER_CHECK(range_noise_m >= 0 && std::isfinite(range_noise_m), where, "range_noise_m must be >= 0");
    FEELER_CHECK(dropout >= 0 && dropout < 1, where, "dropout must be in [0, 1)");
    FEELER_CHECK(mounting_height_m > 0 && std::isfinite(mounting_height_m), where, "mounting_height_m must be > 0");
  }
};

/// One sweep: the returns, each with its ring and the world body it hit.
struct LidarScan {
  static constexpr std::uint32_t kNoBody = std::numeric_limits<std::uint32_t>::max();
  Cloud<float> points;              ///< sensor frame, camera convention (x right, y down, z forward)
  std::vector<std::uint16_t> ring;  ///< index into elevations_deg
  std::vector<std::uint32_t> body;  ///< index into World::bodies
};

/// The unit ray of a laser at elevation `e` (up) and azimuth `a` (right), in the camera convention.
inline Eigen::Vector3d lidar_direction(double elevation_rad, double azimuth_rad) {
  return {std::cos(elevation_rad) * std::sin(azimuth_rad), -std::sin(elevation_rad),
          std::cos(elevation_rad) * std::cos(azimuth_rad)};
}

/// The pose of a level sensor `height_m` above the ground at (x, z) of the world, looking along +z turned by
/// `yaw_rad` to the right.
inline Eigen::Isometry3d lidar_pose(double height_m, double x_m = 0, double z_m = 0, double yaw_rad = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(x_m, -height_m, z_m)).rotate(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()));
  return T;
}

class SpinningLidar {
 public:
  explicit SpinningLidar(LidarSettings s) : s_(std::move(s)) { s_.validate(); }
  const LidarSettings& settings() const { return s_; }

  /// Casts every laser at every azimuth step of the sector (or every direction of the pattern in it); the same
  /// world, pose and seed give the same scan.
  LidarScan scan(const World& world, const Eigen::Isometry3d& T_world_sensor, std::uint64_t seed) const {
    FEELER_CHECK(T_world_sensor.matrix().allFinite(), "sim::SpinningLidar::scan", "T_world_sensor must be finite");
    detail::Rng noise = detail::Rng::derived(seed, 11), drop = detail::Rng::derived(seed, 12);
    detail::Rng mix = detail::Rng::derived(seed, 13);  // the footprint only: the other streams stay as they were
    constexpr double deg = std::numbers::pi / 180.0;
    std::vector<Aabb> boxes;
    for (const Body& b : world.bodies) boxes.push_back(bounds(b.shape));
    LidarScan out;
    Ray ray;
    ray.origin = T_world_sensor.translation();
    const double spread = std::tan(0.5 * s_.beam_divergence_deg * deg);
    const bool footprint = s_.footprint_rays > 0 && spread > 0;
    std::vector<Hit> hits;
    const auto fire = [&](double elevation_rad, double azimuth_rad, std::size_t ring) {
      const Eigen::Vector3d dir_S = lidar_direction(elevation_rad, azimuth_rad);
      ray.direction = T_world_sensor.linear() * dir_S;
      auto hit = first_hit(world, boxes, ray);
      // Both draws happen for every ray, hit or not, so a change of one object leaves the others' noise alone.
      const double n = noise.normal();
      const bool lost = drop.chance(s_.dropout);
      double t = hit ? hit->t : 0;
      if (footprint) {
        hits.clear();
        if (hit) hits.push_back(*hit);
        const double phi = 2 * std::numbers::pi * mix.uniform();
        const Eigen::Vector3d u = ray.direction.unitOrthogonal(), v = ray.direction.cross(u);
        Ray edge = ray;
        for (int k = 0; k < s_.footprint_rays; ++k) {
          const double a = phi + 2 * std::numbers::pi * k / s_.footprint_rays;
          edge.direction = (ray.direction + spread * (std::cos(a) * u + std::sin(a) * v)).normalized();
          if (const auto h = first_hit(world, boxes, edge)) hits.push_back(*h);
        }
        if (hits.empty()) return;
        const auto nearest = *std::min_element(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) {
          return a.t < b.t || (a.t == b.t && a.body < b.body);
        });
        double sum = 0;
        int blended = 0;
        for (const Hit& h : hits)
          if (h.t <= nearest.t + s_.echo_blend_m) sum += h.t, ++blended;
        t = sum / blended;
        if (!hit || hit->t > nearest.t + s_.echo_blend_m) hit = nearest;  // the echo is not the centre's surface
      }
      if (!hit || lost) return;
      const double range = t + s_.range_noise_m * n;
      if (!(range >= s_.min_range_m && range <= s_.max_range_m)) return;
      const Eigen::Vector3d p = range * dir_S;
      out.points.push_back(p.cast<float>());
      out.ring.push_back(static_cast<std::uint16_t>(ring));
      out.body.push_back(static_cast<std::uint32_t>(hit->body));
    };
    if (!s_.directions_deg.empty()) {
      for (const auto& d : s_.directions_deg)
        if (d[0] >= s_.azimuth_min_deg && d[0] < s_.azimuth_max_deg) fire(d[1] * deg, d[0] * deg, 0);
      return out;
    }
    const auto steps =
        static_cast<std::size_t>(std::floor((s_.azimuth_max_deg - s_.azimuth_min_deg) / s_.azimuth_step_deg));
    for (std::size_t a = 0; a < steps; ++a) {
      const double az = (s_.azimuth_min_deg + static_cast<double>(a) * s_.azimuth_step_deg) * deg;
      for (std::size_t r = 0; r < s_.elevations_deg.size(); ++r) fire(s_.elevations_deg[r] * deg, az, r);
    }
    return out;
  }

 private:
  // World::first_hit, with each body's bounding box tested first: a scan is mostly rays that miss the object.
  std::optional<Hit> first_hit(const World& world, const std::vector<Aabb>& boxes, const Ray& ray) const {
    std::optional<Hit> best;
    for (std::size_t i = 0; i < world.bodies.size(); ++i) {
      const double limit = best ? best->t : s_.max_range_m;
      if (boxes[i].bounded && !crosses(boxes[i], ray, limit)) continue;
      const auto t = intersect(ray, world.bodies[i].shape, s_.min_range_m);
      if (t && *t <= limit) best = Hit{*t, i};
    }
    return best;
  }
  static bool crosses(const Aabb& box, const Ray& ray, double t_max) {  // slab test
    double t0 = 0, t1 = t_max;
    for (int k = 0; k < 3; ++k) {
      const double inv = 1.0 / ray.direction[k];  // +-inf for an axis-parallel ray: the comparisons still hold
      double a = (box.min[k] - ray.origin[k]) * inv, b = (box.max[k] - ray.origin[k]) * inv;
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
      if (t0 > t1) return false;
    }
    return true;
  }

  LidarSettings s_;
};

}  // namespace feeler::sim
