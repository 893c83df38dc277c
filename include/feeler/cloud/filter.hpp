// Finite filter and crops (sphere, axis-aligned box): the segmentation step of paper II.C
// ("drop all the 3D points that are out of the antenna's reach").
#pragma once

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "feeler/cloud/detail/for_each_point.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

/// What a filter kept and what it cut, and why. input == kept + non_finite + outside.
struct FilterCounts {
  std::size_t input = 0;
  std::size_t kept = 0;
  std::size_t non_finite = 0;  ///< NaN or Inf in any coordinate (sensor invalid pixels)
  std::size_t outside = 0;     ///< finite, but outside the region
};

template <class S>
struct Filtered {
  Cloud<S> points;
  FilterCounts counts;
};

struct FilteredIndices {
  std::vector<std::uint32_t> indices;  ///< into the input cloud, ascending
  FilterCounts counts;
};

/// The region that keeps every finite point.
struct Everywhere {
  template <class S>
  constexpr bool contains(const Point3<S>&) const { return true; }
};

/// Closed ball: |p - center| <= radius_m.
template <class S>
struct Sphere {
  Point3<S> center = Point3<S>::Zero();
  S radius_m = 1;
  bool contains(const Point3<S>& p) const { return (p - center).squaredNorm() <= radius_m * radius_m; }
};

/// Closed axis-aligned box: min <= p <= max per axis.
template <class S>
struct Box {
  Point3<S> min = Point3<S>::Constant(-1);
  Point3<S> max = Point3<S>::Constant(1);
  bool contains(const Point3<S>& p) const { return (p.array() >= min.array()).all() && (p.array() <= max.array()).all(); }
};

template <class R, class S>
concept Region = requires(const R& r, const Point3<S>& p) {
  { r.contains(p) } -> std::convertible_to<bool>;
};

namespace detail {
template <class S>
void validate_region(const Sphere<S>& s) {
  FEELER_CHECK(s.center.allFinite(), "Sphere", "center must be finite");
  FEELER_CHECK(std::isfinite(s.radius_m) && s.radius_m >= 0, "Sphere", "radius_m must be finite and >= 0");
}
template <class S>
void validate_region(const Box<S>& b) {
  FEELER_CHECK(b.min.allFinite() && b.max.allFinite(), "Box", "corners must be finite");
  FEELER_CHECK((b.min.array() <= b.max.array()).all(), "Box", "min must not exceed max on any axis");
}
inline void validate_region(const Everywhere&) {}
template <class R>
void validate_region(const R&) {}  // user regions validate themselves

/// Visits every finite point inside the region and fills counts.
template <PointCloud C, class R, class F>
FilterCounts visit_inside(const C& cloud, const R& region, F&& keep) {
  validate_region(region);
  FilterCounts counts;
  counts.input = feeler::size(cloud);
  for_each_point(cloud, [&](std::size_t i, const Point3<scalar_t<C>>& p) {
    if (!p.allFinite()) {
      ++counts.non_finite;
    } else if (!region.contains(p)) {
      ++counts.outside;
    } else {
      ++counts.kept;
      keep(i, p);
    }
  });
  return counts;
}
}  // namespace detail

/// The finite points inside `region`, in input order.
template <PointCloud C, class R = Everywhere>
  requires Region<R, scalar_t<C>>
Filtered<scalar_t<C>> crop(const C& cloud, const R& region = {}) {
  Filtered<scalar_t<C>> out;
  out.points.reserve(feeler::size(cloud));
  out.counts = detail::visit_inside(cloud, region, [&](std::size_t, const auto& p) { out.points.push_back(p); });
  return out;
}

/// Indices of the finite points inside `region`, ascending.
template <PointCloud C, class R = Everywhere>
  requires Region<R, scalar_t<C>>
FilteredIndices crop_indices(const C& cloud, const R& region = {}) {
  FEELER_CHECK(feeler::size(cloud) <= UINT32_MAX, "crop_indices", "cloud has more than 2^32-1 points");
  FilteredIndices out;
  out.counts = detail::visit_inside(cloud, region, [&](std::size_t i, const auto&) {
    out.indices.push_back(static_cast<std::uint32_t>(i));
  });
  return out;
}

/// The finite points, in input order (NaN/Inf dropped and counted).
template <PointCloud C>
Filtered<scalar_t<C>> finite(const C& cloud) {
  return crop(cloud, Everywhere{});
}

}  // namespace feeler
