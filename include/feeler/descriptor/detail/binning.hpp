// The shared two-pass binning behind both descriptor variants (paper II.C): xy bounds, then counts per bin.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "feeler/cloud/detail/for_each_point.hpp"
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

/// xy bounding box of the finite points; false when there is none.
template <PointCloud C>
bool finite_xy_bounds(const C& cloud, XyRect& out) {
  using S = scalar_t<C>;
  S x_min = std::numeric_limits<S>::infinity(), y_min = x_min;
  S x_max = -x_min, y_max = -x_min;
  bool any = false;
  for_each_point(cloud, [&](std::size_t, const auto& p) {
    if (!finite3(p)) return;
    any = true;
    x_min = std::min(x_min, p.x());
    x_max = std::max(x_max, p.x());
    y_min = std::min(y_min, p.y());
    y_max = std::max(y_max, p.y());
  });
  if (any) out = {double(x_min), double(x_max), double(y_min), double(y_max)};
  return any;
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
  const AxisBinner column_of(out.window.x_min_m, out.window.x_max_m, columns);
  const AxisBinner line_of(out.window.y_min_m, out.window.y_max_m, lines);
  std::uint32_t* const counts = bins.data();
  std::size_t non_finite = 0, outside = 0;
  for_each_point(cloud, [&](std::size_t, const auto& p) {
    if (!finite3(p)) {
      ++non_finite;
      return;
    }
    const double x = p.x(), y = p.y();
    if (!out.window.contains(x, y)) {
      ++outside;
      return;
    }
    ++counts[std::size_t{line_of(y)} * columns + column_of(x)];
  });
  out.counts.non_finite = non_finite;
  out.counts.outside_window = outside;
  out.counts.used = out.counts.input - non_finite - outside;
  return out;
}

}  // namespace feeler::detail
