// The four per-line metrics N, W, P, rho of paper II.C (thesis notation) and their normalisation to [0,1].
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

#include "feeler/core/check.hpp"
#include "feeler/descriptor/bin_grid.hpp"
#include "feeler/descriptor/line_histogram_layout.hpp"

namespace feeler {

/// Raw metrics of one line, in bins and points (before normalisation).
struct LineStats {
  std::size_t clusters = 0;        ///< N: maximal runs of occupied bins
  std::size_t widest_cluster = 0;  ///< W: bins in the widest run
  std::size_t cluster_points = 0;  ///< P: points in the most populated run
  std::size_t points = 0;          ///< points in the line; the paper's rho = points / columns
};

/// Raw metrics of one line of bin counts, left to right.
inline LineStats line_stats(std::span<const std::uint32_t> line_bins) {
  LineStats s;
  std::size_t run_bins = 0;
  std::size_t run_points = 0;
  auto close_run = [&] {
    if (run_bins == 0) return;
    ++s.clusters;
    s.widest_cluster = std::max(s.widest_cluster, run_bins);
    s.cluster_points = std::max(s.cluster_points, run_points);
    run_bins = run_points = 0;
  };
  for (const std::uint32_t count : line_bins) {
    s.points += count;
    if (count != 0) {
      ++run_bins;
      run_points += count;
    } else {
      close_run();
    }
  }
  close_run();
  return s;
}

/// Writes the normalised descriptor of `grid` into `out` (4 * lines floats, metric-major, see layout.hpp).
/// Normalisation, each value in [0,1]; an empty grid gives all zeros:
// clang-format off
///   N   / ceil(columns / 2)     alternating occupied and empty bins is the most clusters a line can
///                               hold, so 1 is reachable.
///   W   / columns               a cluster spanning the whole line is 1.
///   P   / points in the densest line
///                               the same reference as rho, so P <= rho and rho - P is the mass outside
///                               the main cluster; independent of the object's point count.
///   rho / points in the densest line (points in this line over it)
///                               the vertical mass profile, densest line = 1, independent of the point
///                               count and of the column count.
// clang-format on
inline void write_line_descriptor(const BinGridView& grid, std::span<float> out) {
  const std::size_t lines = grid.lines();
  const std::size_t columns = grid.columns();
  FEELER_CHECK(out.size() == descriptor_dimension(lines), "write_line_descriptor", "out must hold 4 * lines floats");
  std::size_t densest_line_points = 0;
  for (std::size_t l = 0; l < lines; ++l) {
    std::size_t points = 0;
    for (const std::uint32_t count : grid.line(l)) points += count;
    densest_line_points = std::max(densest_line_points, points);
  }
  // Divisions, not reciprocals: 56 per object cost nothing and make a/b exact to one float rounding.
  const auto ratio = [](std::size_t num, std::size_t den) {
    return den == 0 ? 0.0f : static_cast<float>(static_cast<double>(num) / static_cast<double>(den));
  };
  const std::size_t max_clusters = (columns + 1) / 2;
  for (std::size_t l = 0; l < lines; ++l) {
    const LineStats s = line_stats(grid.line(l));
    out[descriptor_index(LineMetric::clusters, l, lines)] = ratio(s.clusters, max_clusters);
    out[descriptor_index(LineMetric::widest_cluster, l, lines)] = ratio(s.widest_cluster, columns);
    // densest_line_points == 0 (empty grid) gives 0 here, never NaN.
    out[descriptor_index(LineMetric::cluster_points, l, lines)] = ratio(s.cluster_points, densest_line_points);
    out[descriptor_index(LineMetric::density, l, lines)] = ratio(s.points, densest_line_points);
  }
}

}  // namespace feeler
