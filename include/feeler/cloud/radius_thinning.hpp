// Exact radius thinning: no two output points closer than r (paper II.C: "no point is within a
// 1 cm radius of another point"). Greedy in input order over a grid of cell size r, so a point is
// tested only against kept points in the 27 cells around it.
#pragma once

#include <cstdint>
#include <vector>

#include "feeler/cloud/cell_grid.hpp"
#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/for_each_point.hpp"
#include "feeler/cloud/voxel_table.hpp"

namespace feeler {

template <class S>
struct ThinningResult {
  Cloud<S> points;                     ///< kept points, in input order
  std::vector<std::uint32_t> indices;  ///< their indices in the input
  FilterCounts counts;                 ///< outside = finite points cut for being closer than r to a kept one
  std::size_t out_of_range = 0;        ///< finite points too far out for the grid (dropped)
};

/// Keeps a point iff it is at least radius_m from every point kept before it.
template <PointCloud C>
ThinningResult<scalar_t<C>> radius_thin(const C& cloud, scalar_t<C> radius_m) {
  using S = scalar_t<C>;
  FEELER_CHECK(std::isfinite(radius_m) && radius_m > 0, "radius_thin", "radius_m must be finite and > 0");
  FEELER_CHECK(feeler::size(cloud) <= UINT32_MAX, "radius_thin", "cloud has more than 2^32-1 points");
  ThinningResult<S> out;
  VoxelTable cells;
  std::vector<std::uint32_t> head;  // cell -> first kept point (index into out.points), or npos
  std::vector<std::uint32_t> next;  // kept point -> next kept point in the same cell
  // Cells a hair wider than r, keyed in double (CellGrid): with float keys or cells exactly r
  // wide, rounding hid kept points closer than r two cells away.
  const CellGrid grid(static_cast<double>(radius_m));
  const S r2 = radius_m * radius_m;
  constexpr auto npos = VoxelTable::npos;

  out.counts.input = feeler::size(cloud);
  for_each_point(cloud, [&](std::size_t i, const Point3<S>& p) {
    if (!p.allFinite()) return void(++out.counts.non_finite);
    const auto key = grid.cell_of(p);
    if (!key) return void(++out.out_of_range);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint32_t c = cells.find(CellGrid::offset(*key, dx, dy, dz));
          if (c == npos) continue;
          for (std::uint32_t k = head[c]; k != npos; k = next[k])
            if ((out.points[k] - p).squaredNorm() < r2) return void(++out.counts.outside);
        }
    const auto [c, inserted] = cells.insert(*key);
    if (inserted) head.push_back(npos);
    next.push_back(head[c]);
    head[c] = static_cast<std::uint32_t>(out.points.size());
    out.points.push_back(p);
    out.indices.push_back(static_cast<std::uint32_t>(i));
    ++out.counts.kept;
  });
  return out;
}

}  // namespace feeler
