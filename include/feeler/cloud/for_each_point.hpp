// One loop over a cloud's points through the traits. The built-in models' point() is an inlined
// load (StridedView's a memcpy), which measured faster than a generic byte-pointer loop.
// Public: any component that reads a PointCloud point by point may use it.
#pragma once

#include <cstddef>

#include "feeler/cloud/traits.hpp"

namespace feeler {

/// Calls f(index, point) for every point, in index order.
template <PointCloud C, class F>
void for_each_point(const C& cloud, F&& f) {
  const std::size_t n = feeler::size(cloud);
  for (std::size_t i = 0; i < n; ++i) f(i, feeler::point(cloud, i));
}

}  // namespace feeler
