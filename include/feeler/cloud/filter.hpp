// Finite filter and crops (sphere, axis-aligned box): the segmentation step of paper II.C
// ("drop all the 3D points that are out of the antenna's reach").
#pragma once

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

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
  /// The same arithmetic, in the same order, as the one-pass front end (RegionScan).
  bool contains(const Point3<S>& p) const {
    const S dx = p.x() - center.x(), dy = p.y() - center.y(), dz = p.z() - center.z();
    return dx * dx + dy * dy + dz * dz <= radius_m * radius_m;
  }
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

/// Classifies points against a region one at a time and keeps the counts. A local object in each
/// hot loop (no callbacks capturing state), so its counters and constants stay in registers.
template <class R, class S>
class RegionScan {
 public:
  explicit RegionScan(const R& region) : region_(region) { validate_region(region); }

  /// True for a finite point inside the region; otherwise counts why it was cut.
  bool inside(const Point3<S>& p) {
    if (!p.allFinite()) return ++non_finite_, false;
    if (!region_.contains(p)) return ++outside_, false;
    return ++kept_, true;
  }

  template <PointCloud C>
  FilterCounts counts(const C&) const {
    return {.input = kept_ + non_finite_ + outside_, .kept = kept_, .non_finite = non_finite_, .outside = outside_};
  }

 private:
  const R& region_;
  std::size_t kept_ = 0, non_finite_ = 0, outside_ = 0;
};

/// The front end of every frame: one squared distance decides. It is <= r^2 only for finite
/// points (NaN never compares true), so points inside need no separate finite test, and the
/// rest are split into outside / non-finite without a branch.
template <class S>
class RegionScan<Sphere<S>, S> {
 public:
  explicit RegionScan(const Sphere<S>& sphere)
      : sphere_(sphere), cx_(sphere.center.x()), cy_(sphere.center.y()), cz_(sphere.center.z()),
        r2_(sphere.radius_m * sphere.radius_m) {
    validate_region(sphere);
  }

  bool inside(const Point3<S>& p) {
    constexpr S max = std::numeric_limits<S>::max();
    // Scalar arithmetic: Eigen's (p - c).squaredNorm() on a 3-vector measured slower here.
    const S dx = p.x() - cx_, dy = p.y() - cy_, dz = p.z() - cz_;
    const S d2 = dx * dx + dy * dy + dz * dz;
    if (d2 <= r2_) return ++kept_, true;
    outside_ += d2 <= max;           // finite and outside
    infinite_distance_ += d2 > max;  // Inf somewhere, or finite but so far out that d2 overflows
    ++rejected_;                     // NaN lands in neither: it is what remains
    return false;
  }

  template <PointCloud C>
  FilterCounts counts(const C& cloud) const {
    FilterCounts c{.input = kept_ + rejected_, .kept = kept_, .non_finite = rejected_ - outside_, .outside = outside_};
    if (infinite_distance_ > 0) {  // rare: split those exactly in a second pass
      c.non_finite = c.outside = 0;
      for (std::size_t i = 0; i < feeler::size(cloud); ++i) {
        const Point3<S> p = feeler::point(cloud, i);
        if (!p.allFinite()) ++c.non_finite;
        else if (!sphere_.contains(p)) ++c.outside;
      }
    }
    return c;
  }

 private:
  const Sphere<S>& sphere_;
  S cx_, cy_, cz_, r2_;
  std::size_t kept_ = 0, outside_ = 0, infinite_distance_ = 0, rejected_ = 0;
};

/// Calls keep(i, p) for every finite point inside the region, in index order, and fills counts.
template <PointCloud C, class R, class F>
FilterCounts visit_inside(const C& cloud, const R& region, F&& keep) {
  RegionScan<R, scalar_t<C>> scan(region);
  const std::size_t n = feeler::size(cloud);
  for (std::size_t i = 0; i < n; ++i) {
    const Point3<scalar_t<C>>& p = feeler::point(cloud, i);
    if (scan.inside(p)) keep(i, p);
  }
  return scan.counts(cloud);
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
