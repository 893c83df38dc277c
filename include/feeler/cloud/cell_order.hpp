// Points reordered cell by cell (cubic cells of a given width, in a dense box over the points), each cell's
// points in their input order. A voxel grid keeps a small cache of the voxels its last points fell in: an
// object whose points come in random order (a merged scan, a simulator's samples) misses that cache at almost
// every point, and the same points cell by cell hit it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

/// Reorders `points` cell by cell, cells `cell_m` wide from the points' lowest corner (x varying fastest, then y,
/// then z), stably. Points that are not all finite, or a box of more cells than points, are left as they are:
/// the order is only an optimisation. `scratch` is the caller's buffer, another vector than `points` (kept from
/// call to call, it saves the allocation). Returns whether the points were sorted.
template <std::floating_point S>
bool order_by_cell(Cloud<S>& points, S cell_m, Cloud<S>& scratch) {
  FEELER_CHECK(std::isfinite(cell_m) && cell_m > 0, "order_by_cell", "cell_m must be finite and > 0");
  FEELER_CHECK(&points != &scratch, "order_by_cell", "scratch must be another vector than points");
  const std::size_t n = points.size();
  if (n < 2 || n >= std::numeric_limits<std::uint32_t>::max()) return false;
  Point3<double> lo = points[0].template cast<double>(), hi = lo;
  for (const auto& p : points) {
    const Point3<double> q = p.template cast<double>();
    if (!q.allFinite()) return false;
    lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  }
  const double inverse = 1.0 / static_cast<double>(cell_m);
  const Point3<double> cells = ((hi - lo) * inverse).array().floor() + 1.0;
  const double cap = static_cast<double>(n);                      // the counts cost no more than the points
  if (!(cells.x() * cells.y() * cells.z() <= cap)) return false;  // (!(<=): also a NaN from 0 * inf)
  const auto nx = static_cast<std::size_t>(cells.x()), ny = static_cast<std::size_t>(cells.y());
  const auto nz = static_cast<std::size_t>(cells.z());
  const auto index = [&](const Point3<S>& p) {
    const Point3<double> c = (p.template cast<double>() - lo) * inverse;
    const auto ix = std::min(nx - 1, static_cast<std::size_t>(c.x()));
    const auto iy = std::min(ny - 1, static_cast<std::size_t>(c.y()));
    const auto iz = std::min(nz - 1, static_cast<std::size_t>(c.z()));
    return static_cast<std::uint32_t>((iz * ny + iy) * nx + ix);
  };
  std::vector<std::uint32_t> cell(n), begin(nx * ny * nz + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++begin[(cell[i] = index(points[i])) + 1];
  for (std::size_t c = 1; c < begin.size(); ++c) begin[c] += begin[c - 1];
  scratch.resize(n);
  for (std::size_t i = 0; i < n; ++i) scratch[begin[cell[i]]++] = points[i];
  points.swap(scratch);
  return true;
}

}  // namespace feeler
