// Exact radius neighbour counts by a cell grid (the density parcel C_rho of paper II.E). Written
// by hand because nanoflann's per-point tree search took 7-8 ms (CPU) on a 5,000-point object here
// and the whole planner's budget is 3 ms; this takes 0.6-0.8 ms (bench/planner.cpp): cells of one
// radius, points sorted by cell into contiguous x, y, z runs, each adjacent cell pair visited once.
// Use it through radius_neighbor_counts (cloud/neighbor_count.hpp).
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "feeler/cloud/cell_grid.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/cloud/voxel_table.hpp"

namespace feeler::detail {

/// counts[i] = number of points p with |p - p_i|^2 < radius^2, p_i itself included: the same
/// float expression ((dx^2 + dy^2) + dz^2) and test as nanoflann's L2_Simple, so the two engines
/// agree exactly. Points must be finite; nullopt when a cell index would leave 32 bits.
template <class S>
std::optional<std::vector<std::uint32_t>> grid_radius_counts(const Cloud<S>& points, S radius_m) {
  const std::size_t n = points.size();
  const CellGrid grid(radius_m);
  VoxelTable table;
  // A guess, never a bound: the table grows as cells come. n / 4 alone over-reserved dense objects
  // (50,000 points of a shrub fill some 400 cells of 5 cm), and allocated and cleared 0.5 MB per call.
  table.reserve(std::min<std::size_t>(n / 4 + 1, 2048));
  std::vector<std::uint32_t> cell(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto key = grid.cell_of(points[i]);
    if (!key) return std::nullopt;
    cell[i] = table.insert(*key).first;
  }

  // Counting sort by cell: each cell's points become one contiguous run of x, y, z arrays.
  const std::uint32_t cells = table.size();
  std::vector<std::uint32_t> begin(cells + 1, 0);
  for (std::uint32_t c : cell) ++begin[c + 1];
  for (std::uint32_t c = 0; c < cells; ++c) begin[c + 1] += begin[c];
  std::vector<std::uint32_t> slot_of(n), fill(begin.begin(), begin.end() - 1);
  std::vector<S> xs(n), ys(n), zs(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t s = fill[cell[i]]++;
    slot_of[i] = s;
    xs[s] = points[i].x();
    ys[s] = points[i].y();
    zs[s] = points[i].z();
  }

  const S r2 = radius_m * radius_m;
  std::vector<std::uint32_t> sorted_counts(n, 1);  // every point counts itself
  auto count_pairs = [&](std::uint32_t i, std::uint32_t j_begin, std::uint32_t j_end) {
    const S x = xs[i], y = ys[i], z = zs[i];
    std::uint32_t mine = 0;
    for (std::uint32_t j = j_begin; j < j_end; ++j) {
      const S dx = x - xs[j], dy = y - ys[j], dz = z - zs[j];
      const std::uint32_t close = ((dx * dx + dy * dy) + dz * dz) < r2;
      mine += close;
      sorted_counts[j] += close;
    }
    sorted_counts[i] += mine;
  };

  constexpr auto offsets = CellGrid::forward_offsets();
  std::vector<std::uint32_t> neighbours;
  for (std::uint32_t c = 0; c < cells; ++c) {
    const VoxelKey key = table.keys()[c];
    neighbours.clear();
    for (const auto& o : offsets) {
      const std::uint32_t other = table.find(CellGrid::offset(key, o[0], o[1], o[2]));
      if (other != VoxelTable::npos) neighbours.push_back(other);
    }
    for (std::uint32_t i = begin[c]; i < begin[c + 1]; ++i) {
      count_pairs(i, i + 1, begin[c + 1]);  // pairs inside the cell, each once
      for (std::uint32_t other : neighbours) count_pairs(i, begin[other], begin[other + 1]);
    }
  }

  std::vector<std::uint32_t> counts(n);
  for (std::size_t i = 0; i < n; ++i) counts[i] = sorted_counts[slot_of[i]];
  return counts;
}

}  // namespace feeler::detail
