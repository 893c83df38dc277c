// Radius neighbour counts for every point (the density parcel C_rho of paper II.E). Two engines
// with one contract: an exact cell grid (the default: about 10x faster than a tree on object
// clouds, bench/planner.cpp) and a nanoflann kd-tree over the cloud itself, without a copy.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "feeler/cloud/detail/grid_radius_counts.hpp"
#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/kdtree.hpp"
#include "feeler/core/execution.hpp"

namespace feeler {

struct NeighborCounts {
  /// counts[i]: finite points p with |p - p_i| < radius (p_i itself included, as PCL's
  /// radiusSearch reports it); 0 for a non-finite p_i.
  std::vector<std::uint32_t> counts;
  std::uint32_t max_count = 0;
  FilterCounts points;  ///< kept = finite points, non_finite = those skipped
};

namespace detail {
template <class D>
struct CountingResultSet {  // nanoflann's result-set interface, keeping only a count
  using DistanceType = D;   // DistanceType, IndexType and sort(): what nanoflann >= 1.5 asks of a result set
  using IndexType = std::uint32_t;
  D radius2;
  std::uint32_t count = 0;
  void init() { count = 0; }
  std::size_t size() const { return count; }
  bool full() const { return true; }
  bool addPoint(D d2, std::uint32_t) {
    count += d2 < radius2;
    return true;
  }
  D worstDist() const { return radius2; }
  void sort() {}
};
}  // namespace detail

/// The kd-tree engine: nanoflann over the finite points, counting without neighbour lists.
template <PointCloud C>
NeighborCounts radius_neighbor_counts_kdtree(const C& cloud, scalar_t<C> radius_m) {
  using S = scalar_t<C>;
  FEELER_CHECK(std::isfinite(radius_m) && radius_m > 0, "radius_neighbor_counts", "radius_m must be finite and > 0");
  NeighborCounts out;
  const std::size_t n = feeler::size(cloud);
  out.counts.assign(n, 0);
  FilteredIndices finite_points = crop_indices(cloud);
  out.points = finite_points.counts;
  if (finite_points.indices.empty()) return out;

  // Index the finite subset only when there is something to skip: otherwise no copy at all.
  const bool all_finite = finite_points.counts.non_finite == 0;
  NanoflannAdaptor<C> adaptor(cloud, all_finite ? nullptr : &finite_points.indices);
  const KdTree3<C> tree(3, adaptor, nano::tree_parameters(16));  // the constructor builds it

  detail::CountingResultSet<S> result{radius_m * radius_m};
  const auto params = nano::search_parameters();
  for (std::uint32_t i : finite_points.indices) {
    const Point3<S> q = feeler::point(cloud, i);
    result.init();
    tree.findNeighbors(result, q.data(), params);
    out.counts[i] = result.count;
    out.max_count = std::max(out.max_count, result.count);
  }
  return out;
}

/// counts[i] for every point (see NeighborCounts), by the cell grid; the kd-tree takes over only
/// when coordinates are so large that a cell index would leave 32 bits. `exec` runs the grid's cells
/// (core/execution.hpp): the counts are the same for every policy.
template <PointCloud C, ExecutionPolicy E = Sequential>
NeighborCounts radius_neighbor_counts(const C& cloud, scalar_t<C> radius_m, const E& exec = {}) {
  using S = scalar_t<C>;
  FEELER_CHECK(std::isfinite(radius_m) && radius_m > 0, "radius_neighbor_counts", "radius_m must be finite and > 0");
  NeighborCounts out;
  out.counts.assign(feeler::size(cloud), 0);
  FilteredIndices finite_points = crop_indices(cloud);
  out.points = finite_points.counts;
  Cloud<S> compact;  // the grid sorts points by cell anyway; a compact finite copy costs little more
  compact.reserve(finite_points.indices.size());
  for (std::uint32_t i : finite_points.indices) compact.push_back(feeler::point(cloud, i));
  auto grid = detail::grid_radius_counts(compact, radius_m, exec);
  if (!grid) return radius_neighbor_counts_kdtree(cloud, radius_m);
  for (std::size_t k = 0; k < compact.size(); ++k) {
    out.counts[finite_points.indices[k]] = (*grid)[k];
    out.max_count = std::max(out.max_count, (*grid)[k]);
  }
  return out;
}

}  // namespace feeler
