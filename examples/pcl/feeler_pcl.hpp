// PCL adapter (paper II.C clouds): pcl::PointCloud<PointT> as a feeler::PointCloud, no copy.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <type_traits>

#include <feeler/cloud/traits.hpp>

namespace feeler::pcl_adapter {

/// The only fields the adapter reads: x, y, z of one floating-point type (PCL's are float).
template <class P>
concept HasXyz = requires(const P& p) {
  requires std::floating_point<std::remove_cvref_t<decltype(p.x)>>;
  requires std::same_as<std::remove_cvref_t<decltype(p.x)>, std::remove_cvref_t<decltype(p.y)>>;
  requires std::same_as<std::remove_cvref_t<decltype(p.x)>, std::remove_cvref_t<decltype(p.z)>>;
};

template <HasXyz P>
using xyz_scalar_t = std::remove_cvref_t<decltype(std::declval<const P&>().x)>;

/// x, y, z packed one after another in the struct, checked with offsetof rather than assumed
/// (true for PCL's PointXYZ, PointXYZI, PointXYZRGB(A), PointNormal ...; a user type may differ).
template <class P>
concept XyzAdjacent = HasXyz<P> && std::is_standard_layout_v<P> && requires {
  requires offsetof(P, y)
  == offsetof(P, x) + sizeof(xyz_scalar_t<P>);
  requires offsetof(P, z)
  == offsetof(P, x) + 2 * sizeof(xyz_scalar_t<P>);
};

}  // namespace feeler::pcl_adapter

namespace feeler {

template <class P>
requires pcl_adapter::HasXyz<P>
struct CloudTraits<pcl::PointCloud<P>> {
  using Scalar = pcl_adapter::xyz_scalar_t<P>;
  using Type = pcl::PointCloud<P>;
  static std::size_t size(const Type& c) { return c.size(); }
  static Point3<Scalar> point(const Type& c, std::size_t i) {
    const P& p = c.points[i];
    return {p.x, p.y, p.z};
  }
  // The pointer fast path reads x, y, z as three adjacent scalars at a fixed stride.
  static const Scalar* data(const Type& c) requires pcl_adapter::XyzAdjacent<P> {
    return c.empty() ? nullptr : &c.points.front().x;
  }
  static constexpr std::size_t stride_bytes(const Type&) requires pcl_adapter::XyzAdjacent<P> { return sizeof(P); }
};

namespace pcl_adapter {

/// Copies any feeler cloud into a PCL cloud (for handing feeler's results to PCL code).
template <class P = pcl::PointXYZ, PointCloud C>
requires HasXyz<P> pcl::PointCloud<P> to_pcl(const C& cloud) {
  pcl::PointCloud<P> out;
  out.resize(feeler::size(cloud));
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Point3<scalar_t<C>> p = feeler::point(cloud, i);
    out.points[i].x = static_cast<xyz_scalar_t<P>>(p.x());
    out.points[i].y = static_cast<xyz_scalar_t<P>>(p.y());
    out.points[i].z = static_cast<xyz_scalar_t<P>>(p.z());
  }
  out.is_dense = true;
  for (std::size_t i = 0; i < out.size() && out.is_dense; ++i) {
    out.is_dense = std::isfinite(out.points[i].x) && std::isfinite(out.points[i].y) && std::isfinite(out.points[i].z);
  }
  return out;
}

}  // namespace pcl_adapter

}  // namespace feeler
