// Finite filter and crops (sphere, axis-aligned box): the segmentation step of paper II.C
// ("drop all the 3D points that are out of the antenna's reach").
#pragma once

#include <cmath>
#include <concepts>
#include <cstddef>
#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

#include "feeler/cloud/detail/point_block.hpp"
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

// A region may also offer `__m128 contains(const detail::PointBlock&) const` (float only): the
// same test on four lanes as an all-ones/all-zeros mask, needing to be right only for finite
// lanes. The scans then take four points at a time; without it they call contains() per lane.

/// The region that keeps every finite point.
struct Everywhere {
  template <class S>
  constexpr bool contains(const Point3<S>&) const { return true; }
#if FEELER_POINT_BLOCKS
  __m128 contains(const detail::PointBlock&) const { return _mm_castsi128_ps(_mm_set1_epi32(-1)); }
#endif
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
#if FEELER_POINT_BLOCKS
  __m128 contains(const detail::PointBlock& b) const requires std::same_as<S, float> {
    auto within = [](__m128 v, float lo, float hi) {
      return _mm_and_ps(_mm_cmpge_ps(v, _mm_set1_ps(lo)), _mm_cmple_ps(v, _mm_set1_ps(hi)));
    };
    return _mm_and_ps(_mm_and_ps(within(b.x, min.x(), max.x()), within(b.y, min.y(), max.y())),
                      within(b.z, min.z(), max.z()));
  }
#endif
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

/// Classifies points against a region and keeps the counts: one at a time, or four at a time
/// for float clouds (the same decisions). A local object in each hot loop (no callbacks
/// capturing state), so its counters and constants stay in registers.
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

#if FEELER_POINT_BLOCKS
  /// Bits of the lanes (of those in `lanes`) holding a finite point inside the region.
  FEELER_ALWAYS_INLINE unsigned inside(const PointBlock& b, unsigned lanes) {
    if constexpr (std::same_as<S, float> && requires { _mm_movemask_ps(region_.contains(b)); }) {
      const __m128 zero = _mm_setzero_ps();  // x * 0 is 0 exactly for finite x, NaN otherwise
      const __m128 finite = _mm_and_ps(_mm_and_ps(_mm_cmpeq_ps(_mm_mul_ps(b.x, zero), zero),
                                                  _mm_cmpeq_ps(_mm_mul_ps(b.y, zero), zero)),
                                       _mm_cmpeq_ps(_mm_mul_ps(b.z, zero), zero));
      const __m128 in = _mm_and_ps(finite, region_.contains(b));
      block_points_ += static_cast<std::size_t>(std::countr_one(lanes));
      count_lanes(block_finite_, finite);
      count_lanes(block_inside_, in);
      return mask_bits(in);
    } else {  // lane by lane through contains()
      const BlockLanes l(b);
      unsigned kept = 0;
      for (unsigned m = lanes; m; m &= m - 1) {
        const int j = lowest_lane(m);
        if (inside(Point3<S>(l.x[j], l.y[j], l.z[j]))) kept |= 1u << j;
      }
      return kept;
    }
  }
#endif

  /// Adds the counts of a scan over other points of the same cloud.
  void merge(const RegionScan& o) {
    kept_ += o.kept_, non_finite_ += o.non_finite_, outside_ += o.outside_;
#if FEELER_POINT_BLOCKS
    block_points_ += o.block_points_;
    block_finite_ = _mm_add_epi32(block_finite_, o.block_finite_);
    block_inside_ = _mm_add_epi32(block_inside_, o.block_inside_);
#endif
  }

  template <PointCloud C>
  FilterCounts counts(const C&) const {
    FilterCounts c{.input = kept_ + non_finite_ + outside_, .kept = kept_, .non_finite = non_finite_, .outside = outside_};
#if FEELER_POINT_BLOCKS
    const std::size_t finite = lane_sum(block_finite_), in = lane_sum(block_inside_);
    c.input += block_points_;
    c.kept += in;
    c.non_finite += block_points_ - finite;
    c.outside += finite - in;
#endif
    return c;
  }

 private:
  const R region_;  // a copy: regions are small, and a temporary region must not dangle
  std::size_t kept_ = 0, non_finite_ = 0, outside_ = 0;
#if FEELER_POINT_BLOCKS
  std::size_t block_points_ = 0;
  __m128i block_finite_ = _mm_setzero_si128(), block_inside_ = _mm_setzero_si128();
#endif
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

#if FEELER_POINT_BLOCKS
  /// The same test on four lanes; padding lanes beyond `lanes` are NaN and land in no count.
  FEELER_ALWAYS_INLINE unsigned inside(const PointBlock& b, unsigned lanes) requires std::same_as<S, float> {
    const __m128 dx = _mm_sub_ps(b.x, _mm_set1_ps(cx_)), dy = _mm_sub_ps(b.y, _mm_set1_ps(cy_)),
                 dz = _mm_sub_ps(b.z, _mm_set1_ps(cz_));
    const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    const __m128 in = _mm_cmple_ps(d2, _mm_set1_ps(r2_));
    count_lanes(block_kept_, in);
    count_lanes(block_finite_distance_, _mm_cmple_ps(d2, _mm_set1_ps(std::numeric_limits<float>::max())));
    block_max_distance_ = _mm_max_ps(d2, block_max_distance_);  // a NaN d2 leaves it unchanged
    block_points_ += static_cast<std::size_t>(std::countr_one(lanes));
    return mask_bits(in);
  }
#endif

  /// Adds the counts of a scan over other points of the same cloud.
  void merge(const RegionScan& o) {
    kept_ += o.kept_, outside_ += o.outside_, infinite_distance_ += o.infinite_distance_, rejected_ += o.rejected_;
#if FEELER_POINT_BLOCKS
    block_points_ += o.block_points_;
    block_kept_ = _mm_add_epi32(block_kept_, o.block_kept_);
    block_finite_distance_ = _mm_add_epi32(block_finite_distance_, o.block_finite_distance_);
    block_max_distance_ = _mm_max_ps(block_max_distance_, o.block_max_distance_);
#endif
  }

  template <PointCloud C>
  FilterCounts counts(const C& cloud) const {
    std::size_t kept = kept_, rejected = rejected_, outside = outside_, infinite_distance = infinite_distance_;
#if FEELER_POINT_BLOCKS
    const std::size_t block_kept = lane_sum(block_kept_);
    kept += block_kept;
    rejected += block_points_ - block_kept;
    outside += lane_sum(block_finite_distance_) - block_kept;
    infinite_distance += mask_bits(_mm_cmpgt_ps(block_max_distance_, _mm_set1_ps(std::numeric_limits<float>::max())));
#endif
    FilterCounts c{.input = kept + rejected, .kept = kept, .non_finite = rejected - outside, .outside = outside};
    if (infinite_distance > 0) {  // rare: split those exactly in a second pass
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
  const Sphere<S> sphere_;
  S cx_, cy_, cz_, r2_;
  std::size_t kept_ = 0, outside_ = 0, infinite_distance_ = 0, rejected_ = 0;
#if FEELER_POINT_BLOCKS
  std::size_t block_points_ = 0;
  __m128i block_kept_ = _mm_setzero_si128(), block_finite_distance_ = _mm_setzero_si128();
  __m128 block_max_distance_ = _mm_setzero_ps();
#endif
};

/// Calls keep(i, p) for every finite point inside the region, in index order, and fills counts.
template <PointCloud C, class R, class F>
FilterCounts visit_inside(const C& cloud, const R& region, F&& keep) {
  RegionScan<R, scalar_t<C>> scan(region);
  if constexpr (BlockCloud<C>) {
#if FEELER_POINT_BLOCKS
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
#endif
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
  requires Region<R, scalar_t<C>>
Filtered<scalar_t<C>> crop(const C& cloud, const R& region = {}) {
  Filtered<scalar_t<C>> out;
  out.points.resize(feeler::size(cloud));  // Eigen leaves the points uninitialised: no work
  Point3<scalar_t<C>>* end = out.points.data();
  out.counts = detail::visit_inside(cloud, region, [&](std::size_t, const auto& p) { *end++ = p; });
  out.points.resize(static_cast<std::size_t>(end - out.points.data()));
  return out;
}

/// Indices of the finite points inside `region`, ascending.
template <PointCloud C, class R = Everywhere>
  requires Region<R, scalar_t<C>>
FilteredIndices crop_indices(const C& cloud, const R& region = {}) {
  FEELER_CHECK(feeler::size(cloud) <= UINT32_MAX, "crop_indices", "cloud has more than 2^32-1 points");
  FilteredIndices out;
  out.indices.resize(feeler::size(cloud));
  std::uint32_t* end = out.indices.data();
  out.counts = detail::visit_inside(cloud, region, [&](std::size_t i, const auto&) {
    *end++ = static_cast<std::uint32_t>(i);
  });
  out.indices.resize(static_cast<std::size_t>(end - out.indices.data()));
  return out;
}

/// The finite points, in input order (NaN/Inf dropped and counted).
template <PointCloud C>
Filtered<scalar_t<C>> finite(const C& cloud) {
  return crop(cloud, Everywhere{});
}

}  // namespace feeler
