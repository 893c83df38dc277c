// How an object's points lie in depth behind its front, seen along the view: around every point, the depths
// of the points beside it (across the view and in height, whatever their depth) fitted by a plane, and the
// depth step to the nearest point beside it. A surface, curved or oblique, fits its plane to the sensor's
// noise and steps smoothly; foliage lets the sensor see tens of centimetres behind its front, so its depths
// scatter about any plane and jump between neighbours. The local-geometry descriptor summarises both.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "feeler/cloud/disc_grid.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"
#include "feeler/core/execution.hpp"
#include "feeler/core/simd.hpp"

namespace feeler {

/// A point in view coordinates: across the view, height above the ground, depth along the view (metres).
struct ViewPoint {
  double across = 0, height = 0, depth = 0;
};

/// Least-squares depth = d0 + a (across - mean) + b (height - mean) over some points, with a ridge: the slopes
/// are fitted as if every direction also had a spread of `min_spread_m` (so points on one scan line, which
/// barely vary in height, do not explain depth jumps along the line by a steep plane).
class DepthPlaneSums {
 public:
  /// Sums relative to `reference` (no cancellation far from the sensor).
  explicit DepthPlaneSums(const ViewPoint& reference)
      : ref_(reference), ref_uv_([&](auto i) { return i == 0 ? reference.across : reference.height; }) {}
  // The ten sums go as five pairs of packed doubles (SSE2's, NEON's; plain doubles elsewhere): each lane adds the
  // same product, in the same order, as ten scalar sums, so the values are theirs bit for bit where no multiply-add
  // is fused (the front view at 50,000 points: 4% less time for the whole descriptor).
  FEELER_ALWAYS_INLINE void add(const ViewPoint& p) {
    using simd::Double2;
    const Double2 uv = Double2([&](auto i) { return i == 0 ? p.across : p.height; }) - ref_uv_;
    const double d = p.depth - ref_.depth, u = uv[0], v = uv[1];
    s_uv_ += uv;
    s_dn_ += Double2([&](auto i) { return i == 0 ? d : 1.0; });
    s_uu_vv_ += uv * uv;
    s_ud_vd_ += uv * Double2(d);
    s_uv_dd_ += Double2([&](auto i) { return i == 0 ? u : d; }) * Double2([&](auto i) { return i == 0 ? v : d; });
  }
  /// Adds the points that `to` holds and `from` does not: two sums with this reference, running over one list,
  /// so a stretch of the list takes one step.
  void add_between(const DepthPlaneSums& from, const DepthPlaneSums& to) {
    s_uv_ += to.s_uv_ - from.s_uv_;
    s_dn_ += to.s_dn_ - from.s_dn_;
    s_uu_vv_ += to.s_uu_vv_ - from.s_uu_vv_;
    s_ud_vd_ += to.s_ud_vd_ - from.s_ud_vd_;
    s_uv_dd_ += to.s_uv_dd_ - from.s_uv_dd_;
  }
  std::size_t count() const { return static_cast<std::size_t>(s_dn_[1]); }

  struct Fit {
    ViewPoint mean;                             ///< the points' mean: the plane passes through it
    double slope_across = 0, slope_height = 0;  ///< depth change per metre across and per metre up
    double rms_residual = 0;                    ///< root mean square of depth minus the plane, metres
    /// Depth minus the plane at p.
    double residual(const ViewPoint& p) const {
      return p.depth - mean.depth - slope_across * (p.across - mean.across) - slope_height * (p.height - mean.height);
    }
  };
  /// The ridge fit: (C + s^2 I) [a b]^T = g, with C the covariance of (across, height) and g their covariance
  /// with depth (population, 1/n); the residual is var(depth) - 2 [a b] g + [a b] C [a b]^T. No points: zeros.
  Fit fit(double min_spread_m) const {
    Fit f;
    const double n = s_dn_[1], su = s_uv_[0], sv = s_uv_[1], sd = s_dn_[0], suu = s_uu_vv_[0], svv = s_uu_vv_[1],
                 sud = s_ud_vd_[0], svd = s_ud_vd_[1], suv = s_uv_dd_[0], sdd = s_uv_dd_[1];
    if (n == 0) return f;
    const double mu = su / n, mv = sv / n, md = sd / n;
    f.mean = {ref_.across + mu, ref_.height + mv, ref_.depth + md};
    const double cuu = suu / n - mu * mu, cuv = suv / n - mu * mv, cvv = svv / n - mv * mv;
    const double gu = sud / n - mu * md, gv = svd / n - mv * md, vd = sdd / n - md * md;
    const double l = min_spread_m * min_spread_m;
    const double a11 = cuu + l, a22 = cvv + l, det = a11 * a22 - cuv * cuv;  // > 0: C is positive semidefinite
    if (det > 0) {
      f.slope_across = (a22 * gu - cuv * gv) / det;
      f.slope_height = (a11 * gv - cuv * gu) / det;
    }
    const double a = f.slope_across, b = f.slope_height;
    const double r2 = vd - 2 * (a * gu + b * gv) + (a * a * cuu + 2 * a * b * cuv + b * b * cvv);
    f.rms_residual = std::sqrt(std::max(0.0, r2));
    return f;
  }

 private:
  ViewPoint ref_;
  simd::Double2 ref_uv_;
  simd::Double2 s_uv_{0.0}, s_dn_{0.0}, s_uu_vv_{0.0}, s_ud_vd_{0.0}, s_uv_dd_{0.0};  // (su, sv), (sd, n), ...
};

/// Per point of `points`, in order: its roughness (the rms depth residual of the plane fitted to every point
/// within `radius_m` of it across and in height, itself included, when there are at least `min_points`) and
/// its step (|depth difference| to the nearest other point within `radius_m` across and in height, the lowest
/// index on a tie). Distances across and in height are compared in float, relative to the first point (the
/// neighbour search's). Points without enough neighbours have no roughness, points alone have no step.
/// On a dense front the plane's sums are relative to the first point, and a neighbourhood's points in grid cells
/// wholly inside its disc (about 130 of 220 on the benchmark's shrub) come as the difference of two running sums.
/// A roughness is then a direct fit's up to roundings that grow with the front's extent, not bit for bit: 6e-15
/// m on a rough front a metre wide, 9e-8 m on a noise-free plane 1.5 m wide (1e-9 m adding point by point),
/// against a sensor's millimetres (tested).
struct FrontView {
  std::vector<double> roughness;
  std::vector<double> step;
};

/// `exec` runs the points in chunks (core/execution.hpp), each point's values to its own slot: the lists are
/// the same for every policy.
template <ExecutionPolicy E = Sequential>
FrontView front_view(const std::vector<ViewPoint>& points, double radius_m, double min_spread_m,
                     std::size_t min_points = 3, const E& exec = {}) {
  FEELER_CHECK(std::isfinite(radius_m) && radius_m > 0, "front_view", "radius_m must be finite and > 0");
  FEELER_CHECK(std::isfinite(min_spread_m) && min_spread_m >= 0, "front_view", "min_spread_m must be >= 0");
  FrontView out;
  if (points.empty()) return out;
  // The search is in (across, height) only, in float relative to the first point (the view's scale is metres).
  Cloud<float> flat;
  flat.reserve(points.size());
  for (const ViewPoint& p : points)
    flat.emplace_back(static_cast<float>(p.across - points[0].across), static_cast<float>(p.height - points[0].height),
                      0.0f);
  const DiscGrid<float> grid(flat, static_cast<float>(radius_m));
  std::vector<ViewPoint> in_grid_order(points.size());  // each neighbourhood read one run after another
  for (std::size_t k = 0; k < points.size(); ++k) in_grid_order[k] = points[grid.index(k)];
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();  // neither value is ever NaN
  std::vector<double> roughness(points.size()), step(points.size());
  const auto step_to = [&](std::size_t i, std::uint32_t nearest) {
    return std::abs(points[nearest].depth - points[i].depth);
  };
  if (grid.cells_per_radius() == 3) {
    // Dense: about half a neighbourhood lies in cells wholly inside its disc, which add as the difference of two
    // running sums in the grid's order (running[k] holds the first k), and the nearest is among the 3 x 3 cells
    // around the point (DiscGrid::nearest_within).
    std::vector<DepthPlaneSums> running(points.size() + 1, DepthPlaneSums(points[0]));
    for (std::size_t k = 0; k < points.size(); ++k) (running[k + 1] = running[k]).add(in_grid_order[k]);
    exec.for_each_chunk(points.size(), 64, [&](std::size_t b, std::size_t e, std::size_t) {
      for (std::size_t i = b; i < e; ++i) {
        DepthPlaneSums sums(points[0]);
        grid.visit_within(
            flat[i], [&](std::size_t k, float) { sums.add(in_grid_order[k]); },
            [&](std::size_t from, std::size_t to) { sums.add_between(running[from], running[to]); });
        roughness[i] = sums.count() >= min_points ? sums.fit(min_spread_m).rms_residual : kNone;
        const auto nearest = grid.nearest_within(flat[i], static_cast<std::uint32_t>(i));
        step[i] = nearest ? step_to(i, nearest->first) : kNone;
      }
    });
  } else {
    // Sparse (most LiDAR segments): a few points a disc, summed and searched for the nearest in one pass.
    exec.for_each_chunk(points.size(), 64, [&](std::size_t b, std::size_t e, std::size_t) {
      for (std::size_t i = b; i < e; ++i) {
        DepthPlaneSums sums(points[i]);
        float best = std::numeric_limits<float>::infinity();
        std::uint32_t nearest = std::numeric_limits<std::uint32_t>::max();
        grid.for_each_position_within(flat[i], [&](std::size_t k, float d2) {
          sums.add(in_grid_order[k]);
          const std::uint32_t j = grid.index(k);
          if (j != i && (d2 < best || (d2 == best && j < nearest))) best = d2, nearest = j;
        });
        roughness[i] = sums.count() >= min_points ? sums.fit(min_spread_m).rms_residual : kNone;
        step[i] = nearest != std::numeric_limits<std::uint32_t>::max() ? step_to(i, nearest) : kNone;
      }
    });
  }
  out.roughness.reserve(points.size());
  out.step.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isnan(roughness[i])) out.roughness.push_back(roughness[i]);
    if (!std::isnan(step[i])) out.step.push_back(step[i]);
  }
  return out;
}

}  // namespace feeler
