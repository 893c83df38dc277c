// Rigid transform of a cloud, e.g. camera frame C into antenna frame A (paper II.B, p_A = M p_S).
#pragma once

#include <Eigen/Geometry>

#include "feeler/cloud/filter.hpp"

namespace feeler {

template <class S>
using Isometry3 = Eigen::Transform<S, 3, Eigen::Isometry>;

/// T_to_from * p for every finite point, in input order; non-finite points are dropped and counted.
template <PointCloud C>
Filtered<scalar_t<C>> transform(const C& cloud, const Isometry3<scalar_t<C>>& T_to_from) {
  FEELER_CHECK(T_to_from.matrix().allFinite(), "transform", "transform has non-finite entries");
  Filtered<scalar_t<C>> out;
  out.points.reserve(feeler::size(cloud));
  out.counts = detail::visit_inside(cloud, Everywhere{},
                                    [&](std::size_t, const auto& p) { out.points.push_back(T_to_from * p); });
  return out;
}

}  // namespace feeler
