// Finite filter and crops to a region (cloud/region.hpp): the segmentation step of paper II.C
// ("drop all the 3D points that are out of the antenna's reach").
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "feeler/cloud/detail/region_scan.hpp"
#include "feeler/cloud/point_block.hpp"
#include "feeler/cloud/region.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

template <class S>
struct Filtered {
  Cloud<S> points;
  FilterCounts counts;
};

struct FilteredIndices {
  std::vector<std::uint32_t> indices;  ///< into the input cloud, ascending
  FilterCounts counts;
};

namespace detail {
/// Calls keep(i, p) for every finite point inside the region, in index order, and fills counts.
template <PointCloud C, class R, class F>
FilterCounts visit_inside(const C& cloud, const R& region, F&& keep) {
  RegionScan<R, scalar_t<C>> scan(region);
  if constexpr (BlockCloud<C>) {
    for_each_block(cloud, [&](std::size_t i0, const PointBlock& b, unsigned lanes) FEELER_ALWAYS_INLINE {
      unsigned m = scan.inside(b, lanes);
      if (m == 0xF) {  // unrolled: a loop over the bits mispredicts its exit
        for (std::size_t j = 0; j < 4; ++j) keep(i0 + j, feeler::point(cloud, i0 + j));
        return;
      }
      for (; m; m &= m - 1) {
        const std::size_t i = i0 + static_cast<std::size_t>(lowest_lane(m));
        keep(i, feeler::point(cloud, i));
      }
    });
  } else {
    const std::size_t n = feeler::size(cloud);
    for (std::size_t i = 0; i < n; ++i) {
      const Point3<scalar_t<C>>& p = feeler::point(cloud, i);
      if (scan.inside(p)) keep(i, p);
    }
  }
  return scan.counts(cloud);
}
}  // namespace detail

/// The finite points inside `region`, in input order.
template <PointCloud C, class R = Everywhere>
requires Region<R, scalar_t<C>> Filtered<scalar_t<C>> crop(const C& cloud, const R& region = {}) {
  Filtered<scalar_t<C>> out;
  out.points.resize(feeler::size(cloud));  // Eigen leaves the points uninitialised: no work
  Point3<scalar_t<C>>* end = out.points.data();
  out.counts = detail::visit_inside(cloud, region, [&](std::size_t, const auto& p) { *end++ = p; });
  out.points.resize(static_cast<std::size_t>(end - out.points.data()));
  return out;
}

/// Indices of the finite points inside `region`, ascending.
template <PointCloud C, class R = Everywhere>
requires Region<R, scalar_t<C>> FilteredIndices crop_indices(const C& cloud, const R& region = {}) {
  FEELER_CHECK(feeler::size(cloud) <= UINT32_MAX, "crop_indices", "cloud has more than 2^32-1 points");
  FilteredIndices out;
  out.indices.resize(feeler::size(cloud));
  std::uint32_t* end = out.indices.data();
  out.counts =
      detail::visit_inside(cloud, region, [&](std::size_t i, const auto&) { *end++ = static_cast<std::uint32_t>(i); });
  out.indices.resize(static_cast<std::size_t>(end - out.indices.data()));
  return out;
}

/// The finite points, in input order (NaN/Inf dropped and counted).
template <PointCloud C>
Filtered<scalar_t<C>> finite(const C& cloud) {
  return crop(cloud, Everywhere{});
}

}  // namespace feeler
