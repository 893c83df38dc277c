// A simulated spinning multi-ring LiDAR (Velodyne, Ouster): the sensors field robots carry beside or
// instead of the paper's Kinect. Rings come from explicit elevation angles; points are returned in the
// library's camera convention (x right, y down, z forward) of the sensor frame.
#pragma once

#include <algorithm>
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

  void validate() const {
    const char* where = "sim::LidarSettings";
    FEELER_CHECK(!elevations_deg.empty(), where, "give at least one ring elevation");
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

  /// Casts every laser at every azimuth step of the sector; the same world, pose and seed give the same scan.
  LidarScan scan(const World& world, const Eigen::Isometry3d& T_world_sensor, std::uint64_t seed) const {
    FEELER_CHECK(T_world_sensor.matrix().allFinite(), "sim::SpinningLidar::scan", "T_world_sensor must be finite");
    detail::Rng noise = detail::Rng::derived(seed, 11), drop = detail::Rng::derived(seed, 12);
    constexpr double deg = std::numbers::pi / 180.0;
    const auto steps =
        static_cast<std::size_t>(std::floor((s_.azimuth_max_deg - s_.azimuth_min_deg) / s_.azimuth_step_deg));
    std::vector<Aabb> boxes;
    for (const Body& b : world.bodies) boxes.push_back(bounds(b.shape));
    LidarScan out;
    Ray ray;
    ray.origin = T_world_sensor.translation();
    for (std::size_t a = 0; a < steps; ++a) {
      const double az = (s_.azimuth_min_deg + static_cast<double>(a) * s_.azimuth_step_deg) * deg;
      for (std::size_t r = 0; r < s_.elevations_deg.size(); ++r) {
        const Eigen::Vector3d dir_S = lidar_direction(s_.elevations_deg[r] * deg, az);
        ray.direction = T_world_sensor.linear() * dir_S;
        const auto hit = first_hit(world, boxes, ray);
        // Both draws happen for every ray, hit or not, so a change of one object leaves the others' noise alone.
        const double n = noise.normal();
        const bool lost = drop.chance(s_.dropout);
        if (!hit || lost) continue;
        const double range = hit->t + s_.range_noise_m * n;
        if (!(range >= s_.min_range_m && range <= s_.max_range_m)) continue;
        const Eigen::Vector3d p = range * dir_S;
        out.points.push_back(p.cast<float>());
        out.ring.push_back(static_cast<std::uint16_t>(r));
        out.body.push_back(static_cast<std::uint32_t>(hit->body));
      }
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
