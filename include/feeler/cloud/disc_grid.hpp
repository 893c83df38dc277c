// Exact fixed-radius neighbour search in a plane: the points' x and y, their z never read (the local-geometry
// descriptor's front view and depth spread search across the view and in height, whatever the depth).
// A dense grid of cells a third of the radius wide, sorted row by row: a query reads, in each of seven rows,
// one run of cells, and skips the distance test in the cells wholly inside its disc. Against RadiusGrid's
// 27 radius-wide cells that reads about half the points and tests a third as many. Sparse points take cells
// a radius wide: three rows a query.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "feeler/cloud/radius_grid.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

template <std::floating_point S>
class DiscGrid {
 public:
  /// Cells are a third of the radius wide where a disc holds at least kDenseNeighbours points on average (over
  /// the points' box), so that whole cells inside it skip the test; a radius wide where it holds fewer, so that a
  /// query reads three rows rather than seven.
  static constexpr double kDenseNeighbours = 8;
  /// A box of cells more than this many times the points (and 65,536) is not allocated: the search falls back
  /// to RadiusGrid's hashed cells (same neighbours, another order). So does a radius whose square is not a normal
  /// number (beyond about 1.8e19 or below 1e-19 in float), where the cells inside the disc cannot skip the test.
  static constexpr std::size_t kMaxCellsPerPoint = 16;

  /// Indexes the x and y of `points`, which must be finite, for queries of radius `radius_m`.
  DiscGrid(const Cloud<S>& points, S radius_m) : r2_(radius_m * radius_m) {
    FEELER_CHECK(std::isfinite(radius_m) && radius_m > 0, "DiscGrid", "radius_m must be finite and > 0");
    const std::size_t n = points.size();
    FEELER_CHECK(n < std::numeric_limits<std::uint32_t>::max(), "DiscGrid", "at most 2^32 - 2 points");
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = points[i].x(), y = points[i].y();
      FEELER_CHECK(std::isfinite(x) && std::isfinite(y), "DiscGrid", "points must be finite");
      if (i == 0) x0 = x1 = x, y0 = y1 = y;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    const double r = radius_m, disc = std::numbers::pi * r * r;
    per_radius_ = static_cast<double>(n) * disc / ((x1 - x0 + r) * (y1 - y0 + r) + disc) >= kDenseNeighbours ? 3 : 1;
    cell_ = r / per_radius_;
    const double w = std::floor((x1 - x0) / cell_) + 1, h = std::floor((y1 - y0) / cell_) + 1;
    const double cap = std::min(static_cast<double>(std::max<std::size_t>(65536, kMaxCellsPerPoint * n)),
                                static_cast<double>(std::numeric_limits<std::uint32_t>::max() - 1));  // cell ids
    if (!std::isnormal(r2_) || !(w * h <= cap)) {  // (!(<=) also takes the NaN of a zero cell's 0 / 0)
      Cloud<S> flat;
      flat.reserve(n);
      for (const auto& p : points) flat.emplace_back(p.x(), p.y(), S(0));
      fallback_.emplace(flat, radius_m);
      order_.resize(n);  // positions are indices
      for (std::uint32_t i = 0; i < n; ++i) order_[i] = i;
      return;
    }
    x0_ = x0, y0_ = y0, width_ = static_cast<std::int64_t>(w), height_ = static_cast<std::int64_t>(h);
    // Counting sort by cell, row after row: the cells of a row are one contiguous run of points.
    std::vector<std::uint32_t> cell(n);
    begin_.assign(static_cast<std::size_t>(width_ * height_) + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      cell[i] = static_cast<std::uint32_t>(row_of(points[i].y()) * width_ + column_of(points[i].x()));
      ++begin_[cell[i] + 1];
    }
    for (std::size_t c = 1; c < begin_.size(); ++c) begin_[c] += begin_[c - 1];
    std::vector<std::uint32_t> fill(begin_.begin(), begin_.end() - 1);
    order_.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) order_[fill[cell[i]]++] = i;
    xy_.reserve(2 * n);
    for (std::uint32_t i : order_) xy_.push_back(points[i].x()), xy_.push_back(points[i].y());
  }

  /// Calls f(index into the indexed cloud, squared distance) for every point p with |p - q|^2 < radius^2 in x and
  /// y, in float as (dx^2 + dy^2): RadiusGrid's value for points with z = 0. A query that is not finite has none.
  template <class F>
  void for_each_within(const Point3<S>& q, F&& f) const {
    for_each_position_within(q, [&](std::size_t k, S d2) { f(order_[k], d2); });
  }

  /// As for_each_within, with each point's position in the grid's order (index(k) is its index): a caller that
  /// keeps its own values in that order reads them one run after another.
  template <class F>
  void for_each_position_within(const Point3<S>& q, F&& f) const {
    visit_within(q, f, [&](std::size_t from, std::size_t to) {
      for (std::size_t k = from; k < to; ++k) f(k, distance2(q, k));
    });
  }

  /// The same points as for_each_position_within, in two kinds: on_point(k, d2) for each point within the radius
  /// in a cell on the disc's edge, and on_run(from, to) for each run of positions [from, to), never empty, in cells
  /// wholly inside the disc, every point of it within (their distances are not computed). A caller that keeps
  /// running sums of its values in the grid's order adds a run in one step. The hashed fallback reports points.
  template <class OnPoint, class OnRun>
  void visit_within(const Point3<S>& q, OnPoint&& on_point, OnRun&& on_run) const {
    if (fallback_) {
      return fallback_->for_each_within(Point3<S>(q.x(), q.y(), S(0)),
                                        [&](std::uint32_t j, S d2) { on_point(static_cast<std::size_t>(j), d2); });
    }
    if (!std::isfinite(q.x()) || !std::isfinite(q.y())) return;
    const S qx = q.x(), qy = q.y();
    // The cells on the disc's edge: about half their points are in, in no order a branch could predict, so the
    // test only fills a list (without a branch) that the calls then follow.
    const auto visit_tested = [&](std::size_t from, std::size_t to) {
      constexpr std::size_t kBlock = 64;
      std::uint32_t in[kBlock];
      S d2s[kBlock];
      for (std::size_t b = from; b < to; b += kBlock) {
        const std::size_t e = std::min(to, b + kBlock);
        std::size_t m = 0;
        for (std::size_t k = b; k < e; ++k) {
          const S d2 = distance2(q, k);
          in[m] = static_cast<std::uint32_t>(k - b), d2s[m] = d2;
          m += d2 < r2_;
        }
        for (std::size_t t = 0; t < m; ++t) on_point(b + in[t], d2s[t]);
      }
    };
    // In cell units. A float d2 and r2_ are within a few float roundings (about 5e-7) of the exact squares, since
    // neither overflows nor underflows here (r2_ is normal, and an inside cell's d2 is below it), so cells a hair
    // (1e-5) inside the disc hold only points within it, and cells a hair outside none.
    const double R = per_radius_, outer = R * (1 + 1e-5), inner = R * (1 - 1e-5);
    const double fx = (static_cast<double>(qx) - x0_) / cell_, fy = (static_cast<double>(qy) - y0_) / cell_;
    const double rows = static_cast<double>(height_), columns = static_cast<double>(width_);
    const std::int64_t row_lo = floor_within(fy - outer, 0, rows), row_hi = floor_within(fy + outer, -1, rows - 1);
    for (std::int64_t row = row_lo; row <= row_hi; ++row) {
      const double bottom = static_cast<double>(row), top = bottom + 1;
      const double near = fy < bottom ? bottom - fy : (fy > top ? fy - top : 0.0);
      const double far = std::max(std::abs(fy - bottom), std::abs(fy - top));
      if (near >= outer) continue;
      const double half_out = std::sqrt(outer * outer - near * near);
      const std::int64_t lo = floor_within(fx - half_out, 0, columns),
                         hi = floor_within(fx + half_out, -1, columns - 1);
      if (lo > hi) continue;
      // Whole cells inside: [in_lo, in_hi], each cell [c, c + 1) within fx +- half_in.
      std::int64_t in_lo = hi + 1, in_hi = hi;
      if (far < inner) {
        const double half_in = std::sqrt(inner * inner - far * far);
        in_lo = std::max(lo, -floor_within(half_in - fx, -columns, 0));  // ceil(fx - half_in)
        in_hi = std::min(hi, floor_within(fx + half_in, 0, columns) - 1);
        if (in_lo > in_hi) in_lo = hi + 1, in_hi = hi;
      }
      const std::size_t base = static_cast<std::size_t>(row * width_);
      const auto at = [&](std::int64_t c) { return begin_[base + static_cast<std::size_t>(c)]; };
      visit_tested(at(lo), at(in_lo));
      if (in_lo <= in_hi && at(in_lo) < at(in_hi + 1)) on_run(at(in_lo), at(in_hi + 1));
      visit_tested(at(in_hi + 1), at(hi + 1));
    }
  }

  /// The index of the nearest point within the radius other than `skip`, the lowest index on a tie, and its squared
  /// distance (for_each_within's); none when no other point is within. Reads the 3 x 3 cells around q first, and
  /// the whole disc only when a point outside them could be as near.
  std::optional<std::pair<std::uint32_t, S>> nearest_within(const Point3<S>& q, std::uint32_t skip) const {
    Nearest best;
    if (!fallback_ && std::isfinite(q.x()) && std::isfinite(q.y())) {
      const double fx = (static_cast<double>(q.x()) - x0_) / cell_, fy = (static_cast<double>(q.y()) - y0_) / cell_;
      const std::int64_t cx = floor_within(fx, -1, static_cast<double>(width_)),
                         cy = floor_within(fy, -1, static_cast<double>(height_));
      // The distance from q to the nearest cell outside the block that holds points (none beyond the grid's edge).
      double gap = std::numeric_limits<double>::infinity();
      if (cx - 1 > 0) gap = std::min(gap, fx - static_cast<double>(cx - 1));
      if (cx + 2 < width_) gap = std::min(gap, static_cast<double>(cx + 2) - fx);
      if (cy - 1 > 0) gap = std::min(gap, fy - static_cast<double>(cy - 1));
      if (cy + 2 < height_) gap = std::min(gap, static_cast<double>(cy + 2) - fy);
      const std::int64_t lo = std::max<std::int64_t>(cx - 1, 0), hi = std::min(cx + 1, width_ - 1);
      for (std::int64_t row = std::max<std::int64_t>(cy - 1, 0); lo <= hi && row <= std::min(cy + 1, height_ - 1);
           ++row) {
        const std::size_t base = static_cast<std::size_t>(row * width_);
        const std::size_t to = begin_[base + static_cast<std::size_t>(hi) + 1];
        for (std::size_t k = begin_[base + static_cast<std::size_t>(lo)]; k < to; ++k)
          best.consider(order_[k], distance2(q, k), skip);
      }
      // A float d2 is within a few roundings of the exact square (see visit_within): a point outside the block is
      // at least `gap` cells away, so a nearest found a hair inside that is the disc's nearest, ties included.
      const double reach = gap * cell_ * (1 - 1e-5);
      const bool complete = gap >= per_radius_ * (1 + 1e-5);  // the block holds the whole disc
      const bool settled = complete || (best.found() && static_cast<double>(best.d2()) < reach * reach);
      if (settled)
        return best.found() && best.d2() < r2_ ? std::optional{std::pair{best.index(), best.d2()}} : std::nullopt;
      best = {};
    }
    for_each_within(q, [&](std::uint32_t j, S d2) { best.consider(j, d2, skip); });
    if (!best.found()) return std::nullopt;
    return std::pair{best.index(), best.d2()};
  }

  /// The index into the indexed cloud of the point at position k in the grid's order.
  std::uint32_t index(std::size_t k) const { return order_[k]; }
  std::size_t size() const { return order_.size(); }
  /// 3 or 1 cells per radius (see kDenseNeighbours); 0 when the hashed fallback searches.
  int cells_per_radius() const { return fallback_ ? 0 : per_radius_; }

 private:
  // floor(v) within [lo, hi], clamped before the cast, so a far query never overflows.
  static std::int64_t floor_within(double v, double lo, double hi) {
    return static_cast<std::int64_t>(std::floor(std::clamp(v, lo, hi)));
  }
  std::int64_t column_of(S x) const {
    return std::min(width_ - 1, static_cast<std::int64_t>((static_cast<double>(x) - x0_) / cell_));
  }
  std::int64_t row_of(S y) const {
    return std::min(height_ - 1, static_cast<std::int64_t>((static_cast<double>(y) - y0_) / cell_));
  }

  // The least (d2, index), without a branch a point's order could mislead: in float, one 64-bit key of the
  // distance's bits (non-negative floats order as their bits) over the index.
  class Nearest {
   public:
    void consider(std::uint32_t j, S d2, std::uint32_t skip) {
      if constexpr (sizeof(S) == 4) {
        const std::uint64_t key = (std::uint64_t{std::bit_cast<std::uint32_t>(d2)} << 32) | j;
        key_ = std::min(key_, j == skip ? kNone : key);
      } else if (j != skip && (!found() || d2 < d2_ || (d2 == d2_ && j < index_))) {
        d2_ = d2, index_ = j, key_ = 0;
      }
    }
    bool found() const { return key_ != kNone; }
    std::uint32_t index() const {
      if constexpr (sizeof(S) == 4)
        return static_cast<std::uint32_t>(key_);
      else
        return index_;
    }
    S d2() const {
      if constexpr (sizeof(S) == 4)
        return std::bit_cast<float>(static_cast<std::uint32_t>(key_ >> 32));
      else
        return d2_;
    }

   private:
    static constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();
    std::uint64_t key_ = kNone;  // float: the key; double: kNone until found
    S d2_ = 0;
    std::uint32_t index_ = 0;
  };

  S distance2(const Point3<S>& q, std::size_t k) const {
    const S dx = q.x() - xy_[2 * k], dy = q.y() - xy_[2 * k + 1];
    return dx * dx + dy * dy;
  }

  S r2_;
  int per_radius_ = 1;
  double cell_ = 1, x0_ = 0, y0_ = 0;
  std::int64_t width_ = 0, height_ = 0;
  std::vector<std::uint32_t> begin_;  // cell (row * width + column)'s points are [begin_[c], begin_[c + 1])
  std::vector<std::uint32_t> order_;  // sorted position -> index in the indexed cloud
  std::vector<S> xy_;                 // x, y of the points in sorted order
  std::optional<RadiusGrid<S>> fallback_;
};

}  // namespace feeler
