// Exact fixed-radius neighbour search over a cloud: cells one radius wide, points sorted by cell, the 27
// cells around a query visited (the local-geometry descriptor's neighbourhoods; the cell grid of the
// planner's radius counts, which are radius_neighbor_counts in neighbor_count.hpp).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "feeler/cloud/cell_grid.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/cloud/voxel_table.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

template <std::floating_point S>
class RadiusGrid {
 public:
  /// Indexes `points`, which must all be finite, for queries of radius `radius_m`. Coordinates so large that a
  /// cell index would leave 32 bits make every query a scan of all points (correct, slower).
  RadiusGrid(const Cloud<S>& points, S radius_m) : grid_(radius_m), r2_(radius_m * radius_m) {
    FEELER_CHECK(std::isfinite(radius_m) && radius_m > 0, "RadiusGrid", "radius_m must be finite and > 0");
    const std::size_t n = points.size();
    std::vector<std::uint32_t> cell(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto key = grid_.cell_of(points[i]);
      if (!key) {
        scan_all_ = true;
        break;
      }
      cell[i] = table_.insert(*key).first;
    }
    if (scan_all_) {
      begin_ = {0, static_cast<std::uint32_t>(n)};
      order_.resize(n);
      for (std::uint32_t i = 0; i < n; ++i) order_[i] = i;
    } else {
      // Counting sort by cell: each cell's points become one contiguous run.
      begin_.assign(table_.size() + 1, 0);
      for (std::uint32_t c : cell) ++begin_[c + 1];
      for (std::uint32_t c = 0; c < table_.size(); ++c) begin_[c + 1] += begin_[c];
      std::vector<std::uint32_t> fill(begin_.begin(), begin_.end() - 1);
      order_.resize(n);
      for (std::uint32_t i = 0; i < n; ++i) order_[fill[cell[i]]++] = i;
    }
    sorted_.reserve(n);
    for (std::uint32_t i : order_) sorted_.push_back(points[i]);
  }

  /// Calls f(index into the indexed cloud, squared distance) for every point p with |p - q|^2 < radius^2, the
  /// same float expression ((dx^2 + dy^2) + dz^2) as radius_neighbor_counts.
  template <class F>
  void for_each_within(const Point3<S>& q, F&& f) const {
    // Most points of the 27 cells are out, in no order a branch could predict, so the test only fills a list
    // (without a branch) that the calls then follow.
    const auto visit = [&](std::uint32_t from, std::uint32_t to) {
      constexpr std::uint32_t kBlock = 64;
      std::uint32_t in[kBlock];
      S d2s[kBlock];
      for (std::uint32_t b = from; b < to; b += std::min(kBlock, to - b)) {
        const std::uint32_t e = b + std::min(kBlock, to - b);
        std::uint32_t m = 0;
        for (std::uint32_t j = b; j < e; ++j) {
          const S dx = q.x() - sorted_[j].x(), dy = q.y() - sorted_[j].y(), dz = q.z() - sorted_[j].z();
          const S d2 = (dx * dx + dy * dy) + dz * dz;
          in[m] = order_[j], d2s[m] = d2;
          m += d2 < r2_;
        }
        for (std::uint32_t t = 0; t < m; ++t) f(in[t], d2s[t]);
      }
    };
    if (scan_all_) return visit(0, static_cast<std::uint32_t>(sorted_.size()));
    const auto key = grid_.cell_of(q);
    if (!key) return;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint32_t c = table_.find(CellGrid::offset(*key, dx, dy, dz));
          if (c != VoxelTable::npos) visit(begin_[c], begin_[c + 1]);
        }
  }

 private:
  CellGrid grid_;
  S r2_;
  VoxelTable table_;
  bool scan_all_ = false;
  std::vector<std::uint32_t> begin_;  // cell c's points are sorted_[begin_[c], begin_[c + 1])
  std::vector<std::uint32_t> order_;  // sorted position -> index in the indexed cloud
  Cloud<S> sorted_;
};

}  // namespace feeler
