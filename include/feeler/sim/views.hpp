// Views of an object the paper's Kinect setting never gives: a spinning LiDAR at road ranges, and Kinect
// views subsampled, noisier or half occluded. They test descriptors on the data real robots see.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"
#include "feeler/sim/depth_camera.hpp"
#include "feeler/sim/detail/rng.hpp"
#include "feeler/sim/lidar.hpp"
#include "feeler/sim/objects.hpp"
#include "feeler/sim/world.hpp"

namespace feeler::sim {

/// One object on flat ground seen by a spinning LiDAR.
struct LidarView {
  SimObject object;
  double range_m = 0;              ///< from the sensor to the object's nearest point, horizontally
  Cloud<float> segment;            ///< the returns from the object, levelled ground frame (ground y = 0, y down)
  std::size_t ground_returns = 0;  ///< returns from the ground in the scanned sector (not in the segment)
};

struct LidarViewSettings {
  double min_range_m = 2;  ///< drawn per seed in [min_range_m, max_range_m]
  double max_range_m = 25;
  /// Fewer returns than this: the object is scanned again at other ranges in [min_range_m, max_range_m], nearest
  /// to the drawn one first (a low object near the sensor passes under every ring), as a labelled data set keeps
  /// only segments with enough points; the view with the most returns is kept if none has enough.
  std::size_t min_points = 20;
  double lateral_max_m = 1.0;    ///< object offset to either side of the heading
  double sector_margin_deg = 5;  ///< the scanned sector is the object's angular extent plus this on each side
  /// A further turn about the vertical, drawn per view in [-this, this] degrees on top of the kind's own jitter:
  /// road and park LiDAR sees walls, fences and hedges along the way obliquely, not face on. 0: none drawn.
  double extra_yaw_deg = 0;
  /// The further turn's size is at least this: drawn in [min_extra_yaw_deg, extra_yaw_deg], either way. A wall or
  /// a fence along a path, seen from the path, is far from face on. 0: drawn in [-extra_yaw_deg, extra_yaw_deg].
  double min_extra_yaw_deg = 0;
  /// The drawn range's median: half of the views in [min_range_m, this], half in [this, max_range_m], each half
  /// uniform (a data set's objects are seldom spread evenly over its range). 0: uniform over the whole interval.
  double median_range_m = 0;
};

/// The object instance (kind, seed) seen from approach `view` (turned about the vertical within the kind's yaw
/// jitter, at a range drawn per view), ahead of a level sensor mounted as `lidar` says; its segment in the
/// levelled ground frame (the sensor's camera-convention frame moved down by the mounting height). Deterministic.
inline LidarView lidar_view(ObjectKind kind, std::uint64_t seed, std::uint64_t view_seed, const LidarSettings& lidar,
                            const LidarViewSettings& s = {}) {
  FEELER_CHECK(0 < s.min_range_m && s.min_range_m <= s.max_range_m && std::isfinite(s.max_range_m) &&
                   s.lateral_max_m >= 0 && s.sector_margin_deg >= 0,
               "sim::LidarViewSettings", "need 0 < min_range_m <= max_range_m, finite, and non-negative margins");
  FEELER_CHECK(std::isfinite(s.extra_yaw_deg) && s.extra_yaw_deg >= 0 && s.extra_yaw_deg <= 180,
               "sim::LidarViewSettings", "extra_yaw_deg must be in [0, 180]");
  FEELER_CHECK(s.min_extra_yaw_deg >= 0 && s.min_extra_yaw_deg <= s.extra_yaw_deg, "sim::LidarViewSettings",
               "min_extra_yaw_deg must be in [0, extra_yaw_deg]");
  FEELER_CHECK(s.median_range_m == 0 || (s.median_range_m >= s.min_range_m && s.median_range_m <= s.max_range_m),
               "sim::LidarViewSettings", "median_range_m must be 0 or in [min_range_m, max_range_m]");
  detail::Rng rng =
      detail::Rng::derived(seed ^ (view_seed * 0xA24BAED4963EE407ull), 2000 + static_cast<std::uint64_t>(kind));
  // One draw either way, so a median moves the range alone; views without one keep their draw and its rounding.
  double range = 0;
  if (s.median_range_m > 0) {
    const double u = rng.uniform();
    range = u < 0.5 ? s.min_range_m + (s.median_range_m - s.min_range_m) * (2 * u)
                    : s.median_range_m + (s.max_range_m - s.median_range_m) * (2 * u - 1);
  } else {
    range = rng.uniform(s.min_range_m, s.max_range_m);
  }
  const double lateral = rng.uniform(-s.lateral_max_m, s.lateral_max_m);
  const double jitter = detail::yaw_jitter_rad(kind);
  double yaw = rng.uniform(-jitter, jitter);
  // A size, then a side: two draws, so only with a minimum; views without one keep their draw and its rounding.
  if (s.min_extra_yaw_deg > 0) {
    const double turn = rng.uniform(s.min_extra_yaw_deg, s.extra_yaw_deg);
    yaw += (rng.chance(0.5) ? -turn : turn) * 3.14159265358979323846 / 180;
  } else if (s.extra_yaw_deg > 0) {
    yaw += rng.uniform(-s.extra_yaw_deg, s.extra_yaw_deg) * 3.14159265358979323846 / 180;
  }
  const SimObject at_origin = make_object(kind, seed, {0, 0, yaw});
  const Aabb box = at_origin.bounds();
  // The drawn range, then 12 others across the interval, nearest to it first.
  std::vector<double> ranges{range};
  for (int i = 0; i < 12; ++i) ranges.push_back(s.min_range_m + (s.max_range_m - s.min_range_m) * i / 11.0);
  std::stable_sort(ranges.begin() + 1, ranges.end(),
                   [&](double a, double b) { return std::abs(a - range) < std::abs(b - range); });
  LidarView best, view;
  for (std::size_t attempt = 0; attempt < ranges.size(); ++attempt) {
    range = ranges[attempt];
    view.object = make_object(kind, seed, {lateral, range - box.min.z(), yaw});
    World world;
    world.add(make_ground());
    world.add(view.object.bodies);
    // A sector around the object keeps the scan cheap.
    const Aabb b = view.object.bounds();
    constexpr double deg = 180.0 / 3.14159265358979323846;
    double a0 = 1e9, a1 = -1e9;
    for (double x : {b.min.x(), b.max.x()})
      for (double z : {b.min.z(), b.max.z()}) {
        const double a = std::atan2(x, z) * deg;
        a0 = std::min(a0, a), a1 = std::max(a1, a);
      }
    LidarSettings ls = lidar;
    ls.azimuth_min_deg = a0 - s.sector_margin_deg;
    ls.azimuth_max_deg = a1 + s.sector_margin_deg;
    const LidarScan scan =
        SpinningLidar(ls).scan(world, lidar_pose(lidar.mounting_height_m), (seed * 0x9E37 + view_seed) * 64 + attempt);
    view.segment.clear();
    view.ground_returns = 0;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      if (scan.body[i] == 0) {
        ++view.ground_returns;
        continue;
      }
      view.segment.push_back(scan.points[i] - Point3<float>(0, static_cast<float>(lidar.mounting_height_m), 0));
    }
    view.range_m = range;
    if (view.segment.size() >= s.min_points) return view;
    if (attempt == 0 || view.segment.size() > best.segment.size()) best = view;
  }
  return best;
}

/// Every `step`-th pixel of an organised width x height cloud along both axes: the same view from a camera of
/// 1/step the resolution (the Kinect's 640x480 at step 2, 4, 8: 320x240, 160x120, 80x60).
inline Cloud<float> subsample(const Cloud<float>& organised, int width, int step) {
  FEELER_CHECK(width > 0 && step >= 1 && organised.size() % static_cast<std::size_t>(width) == 0, "sim::subsample",
               "need width > 0 dividing the cloud and step >= 1");
  const int height = static_cast<int>(organised.size() / static_cast<std::size_t>(width));
  Cloud<float> out;
  for (int v = 0; v < height; v += step)
    for (int u = 0; u < width; u += step) out.push_back(organised[static_cast<std::size_t>(v * width + u)]);
  return out;
}

/// The camera's settings with its axial noise multiplied by `factor` (2: "twice the noise").
inline DepthCamera::Settings with_noise(DepthCamera::Settings s, double factor) {
  FEELER_CHECK(std::isfinite(factor) && factor >= 0, "sim::with_noise", "factor must be finite and >= 0");
  s.noise_base_m *= factor;
  s.noise_quadratic_per_m *= factor;
  return s;
}

/// Blanks (NaN) every pixel left (`left` true) or right of the column where the object's centre projects:
/// an occluder nearer than the camera's range hides half the object, and nothing of it reaches the crop.
inline void occlude_half(Cloud<float>& organised, const DepthCamera& camera, const SimObject& object,
                         const Eigen::Isometry3d& T_world_camera, bool left) {
  const auto& s = camera.settings();
  FEELER_CHECK(organised.size() == camera.pixel_count(), "sim::occlude_half", "the cloud must be the camera's frame");
  const Aabb b = object.bounds();
  const Eigen::Vector3d c = T_world_camera.inverse() * (0.5 * (b.min + b.max));
  const double u_c = c.z() > 0 ? s.fx_px * c.x() / c.z() + s.cx_px : s.cx_px;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < s.height_px; ++v)
    for (int u = 0; u < s.width_px; ++u)
      if ((u < u_c) == left) organised[static_cast<std::size_t>(v * s.width_px + u)] = Point3<float>::Constant(nan);
}

}  // namespace feeler::sim
