// The shared two-pass binning behind both descriptor variants (paper II.C): xy bounds, then counts per bin.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "feeler/cloud/for_each_point.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"
#include "feeler/descriptor/counts.hpp"
#include "feeler/descriptor/window.hpp"

namespace feeler::detail {

/// Coordinate -> bin index along one axis of `bins` bins over [min, max], with one multiply per point.
/// The max edge is clamped into the last bin (the grid is closed). A zero-width axis, or one so narrow that
/// bins / width overflows, puts every point in bin 0 — no division by zero, no NaN.
class AxisBinner {
 public:
  AxisBinner(double min, double max, std::size_t bins) : bins_(static_cast<double>(bins)), last_(bins - 1) {
    // Half coordinates: max/2 - min/2 cannot overflow for any finite double, max - min can.
    half_min_ = 0.5 * min;
    const double half_width = 0.5 * max - half_min_;
    const double scale = bins_ / half_width;
    scale_ = (half_width > 0 && std::isfinite(scale)) ? scale : 0.0;
  }
  /// Requires min <= v <= max (then t >= 0: rounding is monotone).
  std::uint32_t operator()(double v) const {
    const double t = (0.5 * v - half_min_) * scale_;
    return t < bins_ ? static_cast<std::uint32_t>(t) : last_;
  }

 private:
  double bins_;
  std::uint32_t last_;
  double half_min_ = 0;
  double scale_ = 0;
};

/// For a Point3 or an Eigen 3-vector expression (a cloud's point() may return either).
template <class P>
bool finite3(const P& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

/// xy bounding box of the finite points; false when there is none. Four interleaved min/max accumulators: one
/// chain is bound by the min/max latency (about 4 cycles a point), four chains are not.
template <PointCloud C>
bool finite_xy_bounds(const C& cloud, XyRect& out) {
  using S = scalar_t<C>;
  constexpr std::size_t kLanes = 4;
  constexpr S inf = std::numeric_limits<S>::infinity();
  S x_min[kLanes], x_max[kLanes], y_min[kLanes], y_max[kLanes];
  for (std::size_t k = 0; k < kLanes; ++k) x_min[k] = y_min[k] = inf, x_max[k] = y_max[k] = -inf;
  const auto update = [&](std::size_t k, const auto& p) {
    if (!finite3(p)) return;
    x_min[k] = std::min(x_min[k], S(p.x()));
    x_max[k] = std::max(x_max[k], S(p.x()));
    y_min[k] = std::min(y_min[k], S(p.y()));
    y_max[k] = std::max(y_max[k], S(p.y()));
  };
  const std::size_t n = feeler::size(cloud);
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    for (std::size_t k = 0; k < kLanes; ++k) update(k, feeler::point(cloud, i + k));
  }
  for (; i < n; ++i) update(0, feeler::point(cloud, i));
  for (std::size_t k = 1; k < kLanes; ++k) {
    x_min[0] = std::min(x_min[0], x_min[k]), x_max[0] = std::max(x_max[0], x_max[k]);
    y_min[0] = std::min(y_min[0], y_min[k]), y_max[0] = std::max(y_max[0], y_max[k]);
  }
  if (!(x_min[0] <= x_max[0])) return false;  // no finite point: the accumulators never moved
  out = {double(x_min[0]), double(x_max[0]), double(y_min[0]), double(y_max[0])};
  return true;
}

/// The binning pass. Clip = false when the window is known to hold every finite point (the bounding box), which
/// takes the four compares per point off the hot loop.
template <bool Clip, PointCloud C>
void count_points(const C& cloud, const XyRect& w, std::size_t columns, std::size_t lines, std::uint32_t* counts,
                  std::size_t& non_finite, std::size_t& outside) {
  const AxisBinner column_of(w.x_min_m, w.x_max_m, columns);
  const AxisBinner line_of(w.y_min_m, w.y_max_m, lines);
  const double x0 = w.x_min_m, x1 = w.x_max_m, y0 = w.y_min_m, y1 = w.y_max_m;
  std::size_t skipped = 0, clipped = 0;
  for_each_point(cloud, [&](std::size_t, const auto& p) {
    if (!finite3(p)) {
      ++skipped;
      return;
    }
    const double x = p.x(), y = p.y();
    if constexpr (Clip) {
      if (!(x >= x0 && x <= x1 && y >= y0 && y <= y1)) {
        ++clipped;
        return;
      }
    }
    ++counts[std::size_t{line_of(y)} * columns + column_of(x)];
  });
  non_finite = skipped;
  outside = clipped;
}

struct BinningOutcome {
  DescriptorCounts counts;
  XyRect window;  ///< all zeros when the window came from the points and there was no finite point
};

/// Fills bins[line * columns + column] (bins.size() == columns * lines, columns, lines >= 1) with the counts of
/// the cloud's finite points inside the window. Bin arithmetic is in double whatever the cloud scalar, so a
/// float cloud and the same values as double give identical bins.
template <GridWindow W, PointCloud C>
BinningOutcome bin_points(const C& cloud, const W& window, std::size_t columns, std::size_t lines,
                          std::span<std::uint32_t> bins) {
  FEELER_ASSERT(columns >= 1 && lines >= 1 && bins.size() == columns * lines);
  std::fill(bins.begin(), bins.end(), std::uint32_t{0});
  BinningOutcome out;
  out.counts.input = feeler::size(cloud);
  FEELER_CHECK(out.counts.input <= std::numeric_limits<std::uint32_t>::max(), "LineHistogram",
               "cloud has more than 2^32-1 points (bin counts are 32-bit)");
  XyRect bounds;
  if constexpr (W::needs_point_bounds) {
    if (!finite_xy_bounds(cloud, bounds)) {
      out.counts.non_finite = out.counts.input;  // empty or all non-finite: an all-zero grid
      return out;
    }
  }
  out.window = window.rect(bounds);
  const XyRect& w = out.window;
  const bool holds_bounds =
      W::needs_point_bounds && w.contains(bounds.x_min_m, bounds.y_min_m) && w.contains(bounds.x_max_m, bounds.y_max_m);
  std::size_t non_finite = 0, outside = 0;
  if (holds_bounds) {
    count_points<false>(cloud, w, columns, lines, bins.data(), non_finite, outside);
  } else {
    count_points<true>(cloud, w, columns, lines, bins.data(), non_finite, outside);
  }
  out.counts.non_finite = non_finite;
  out.counts.outside_window = outside;
  out.counts.used = out.counts.input - non_finite - outside;
  return out;
}

}  // namespace feeler::detail
