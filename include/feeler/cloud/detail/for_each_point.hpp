// One loop over a cloud's points: contiguous clouds are read through a byte pointer (no
// per-point traits call, no copy), any other model through its traits.
#pragma once

#include <cstddef>
#include <cstring>

#include "feeler/cloud/traits.hpp"

namespace feeler::detail {

/// Calls f(index, point) for every point, in index order.
template <PointCloud C, class F>
void for_each_point(const C& cloud, F&& f) {
  using S = scalar_t<C>;
  const std::size_t n = feeler::size(cloud);
  if constexpr (ContiguousCloud<C>) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(cloud_traits_t<C>::data(cloud));
    const std::size_t stride = cloud_traits_t<C>::stride_bytes(cloud);
    for (std::size_t i = 0; i < n; ++i, bytes += stride) {
      S xyz[3];
      std::memcpy(xyz, bytes, sizeof xyz);  // memcpy: no aliasing or alignment assumptions
      f(i, Point3<S>(xyz[0], xyz[1], xyz[2]));
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) f(i, feeler::point(cloud, i));
  }
}

}  // namespace feeler::detail
