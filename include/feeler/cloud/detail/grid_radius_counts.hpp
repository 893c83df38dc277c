// Exact radius neighbour counts by a cell grid (the density parcel C_rho of paper II.E). Written
// by hand because nanoflann's per-point tree search took 7-8 ms (CPU) on a 5,000-point object here
// and the whole planner's budget is 3 ms; this takes 0.6-0.8 ms (bench/planner.cpp): cells of one
// radius, points sorted by cell into contiguous x, y, z runs, each adjacent cell pair visited once.
// Use it through radius_neighbor_counts (cloud/neighbor_count.hpp).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "feeler/cloud/cell_grid.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/cloud/voxel_table.hpp"
#include "feeler/core/execution.hpp"

namespace feeler::detail {

/// counts[i] = number of points p with |p - p_i|^2 < radius^2, p_i itself included: the same
/// float expression ((dx^2 + dy^2) + dz^2) and test as nanoflann's L2_Simple, so the two engines
/// agree exactly. Points must be finite; nullopt when a cell index would leave 32 bits. The cells are visited in
/// chunks of kCellsPerChunk by `exec`; each worker counts into its own array and the arrays are added: integer
/// sums, so the counts are the same for every policy.
inline constexpr std::uint32_t kCellsPerChunk = 16;
template <class S, ExecutionPolicy E = Sequential>
std::optional<std::vector<std::uint32_t>> grid_radius_counts(const Cloud<S>& points, S radius_m, const E& exec = {}) {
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
  const std::size_t workers = exec.workers();
  std::vector<std::vector<std::uint32_t>> worker_counts(workers);
  worker_counts[0].assign(n, 1);  // every point counts itself
  auto count_cells = [&](std::size_t c_begin, std::size_t c_end, std::size_t w) {
    std::vector<std::uint32_t>& sorted_counts = worker_counts[w];
    if (sorted_counts.empty()) sorted_counts.assign(n, 0);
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
    std::array<std::uint32_t, offsets.size()> neighbours{};
    for (auto c = static_cast<std::uint32_t>(c_begin); c < c_end; ++c) {
      const VoxelKey key = table.keys()[c];
      std::size_t found = 0;
      for (const auto& o : offsets) {
        const std::uint32_t other = table.find(CellGrid::offset(key, o[0], o[1], o[2]));
        if (other != VoxelTable::npos) neighbours[found++] = other;
      }
      for (std::uint32_t i = begin[c]; i < begin[c + 1]; ++i) {
        count_pairs(i, i + 1, begin[c + 1]);  // pairs inside the cell, each once
        for (std::size_t k = 0; k < found; ++k) count_pairs(i, begin[neighbours[k]], begin[neighbours[k] + 1]);
      }
    }
  };
  exec.for_each_chunk(cells, kCellsPerChunk, count_cells);
  std::vector<std::uint32_t>& sorted_counts = worker_counts[0];
  for (std::size_t w = 1; w < workers; ++w)
    for (std::size_t i = 0; i < worker_counts[w].size(); ++i) sorted_counts[i] += worker_counts[w][i];

  std::vector<std::uint32_t> counts(n);
  for (std::size_t i = 0; i < n; ++i) counts[i] = sorted_counts[slot_of[i]];
  return counts;
}

}  // namespace feeler::detail
