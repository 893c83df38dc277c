// Per-segment statistics that say how a set of LiDAR segments was sensed and cut, to compare the simulator's
// views with real ones beyond accuracy (feeler_segment_stats). Each is a number per segment; sets are compared
// by their medians per label.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "feeler/cloud/radius_grid.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/descriptor/front_view.hpp"

namespace feeler_examples {

struct SegmentStats {
  double points = 0;  ///< finite points
  /// Range noise: the median over points of the rms depth residual of the plane through the points within
  /// 0.15 m across and in height, where there are at least five (front_view.hpp, with the descriptor's 2 cm
  /// ridge, so one scan line is fitted by a line). On a rigid surface: the sensor's noise and the surface's
  /// curvature over 15 cm.
  double noise_m = 0;
  /// Mixed pixels and stragglers: the share of points with no other point within 0.15 m (3-D), where the
  /// segment's median nearest-neighbour distance is below 0.1 m (else the sampling, not stragglers, isolates).
  double isolated = 0;
  /// Dropout: the share of points whose nearest neighbour across and in height is more than twice as far as the
  /// segment's median (a lost return leaves a gap of two spacings along a scan line).
  double gaps = 0;
  /// Partial views: extents across the view and in height (2nd to 98th percentile), the top above the ground,
  /// and the extent in depth, metres.
  double width_m = 0, height_m = 0, top_m = 0, depth_m = 0;
  /// Ground clutter: the share of points less than 5 cm above the ground.
  double near_ground = 0;
};

namespace detail {
inline double quantile_of(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
}  // namespace detail

/// The statistics of one segment in the levelled ground frame (height -y), seen along +z (the frame
/// feeler_evaluate's segments are written in: x across, z along the sensor's ray).
inline SegmentStats segment_stats(const feeler::Cloud<float>& cloud) {
  using feeler::Point3;
  SegmentStats s;
  feeler::Cloud<float> pts;
  for (const auto& p : cloud)
    if (p.allFinite()) pts.push_back(p);
  s.points = static_cast<double>(pts.size());
  if (pts.size() < 2) return s;
  std::vector<feeler::ViewPoint> view;
  std::vector<double> x, h, z;
  for (const auto& p : pts) {
    view.push_back({p.x(), -static_cast<double>(p.y()), p.z()});
    x.push_back(p.x()), h.push_back(-p.y()), z.push_back(p.z());
  }
  s.noise_m = detail::quantile_of(feeler::front_view(view, 0.15, 0.02, 5).roughness, 0.5);
  // Nearest neighbours by a full scan: segments are small.
  std::vector<double> nn3(pts.size(), std::numeric_limits<double>::infinity()), nn2 = nn3;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j) {
      if (i == j) continue;
      const double dx = x[i] - x[j], dh = h[i] - h[j], dz = z[i] - z[j];
      nn3[i] = std::min(nn3[i], std::sqrt(dx * dx + dh * dh + dz * dz));
      nn2[i] = std::min(nn2[i], std::sqrt(dx * dx + dh * dh));
    }
  const double median3 = detail::quantile_of(nn3, 0.5), median2 = detail::quantile_of(nn2, 0.5);
  std::size_t isolated = 0, gaps = 0, low = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    isolated += median3 < 0.1 && nn3[i] > 0.15;
    gaps += nn2[i] > 2 * median2;
    low += h[i] < 0.05;
  }
  const double n = s.points;
  s.isolated = static_cast<double>(isolated) / n;
  s.gaps = static_cast<double>(gaps) / n;
  s.near_ground = static_cast<double>(low) / n;
  s.width_m = detail::quantile_of(x, 0.98) - detail::quantile_of(x, 0.02);
  s.height_m = detail::quantile_of(h, 0.98) - detail::quantile_of(h, 0.02);
  s.top_m = *std::max_element(h.begin(), h.end());
  s.depth_m = *std::max_element(z.begin(), z.end()) - *std::min_element(z.begin(), z.end());
  return s;
}

}  // namespace feeler_examples
