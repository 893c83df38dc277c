// The hot scan of every crop and voxel pass: classify points against a region and keep the
// counts, one point at a time or four at a time (the same decisions). The agent's crop (reach
// above the ground) and the sphere get their own scan, where one squared distance decides.
#pragma once

#include <bit>
#include <concepts>
#include <cstddef>
#include <limits>
#include <type_traits>

#include "feeler/cloud/point_block.hpp"
#include "feeler/cloud/region.hpp"
#include "feeler/cloud/traits.hpp"

namespace feeler {

/// What a filter kept and what it cut, and why. input == kept + non_finite + outside.
struct FilterCounts {
  std::size_t input = 0;
  std::size_t kept = 0;
  std::size_t non_finite = 0;  ///< NaN or Inf in any coordinate (sensor invalid pixels)
  std::size_t outside = 0;     ///< finite, but outside the region
};

namespace detail {

/// Any region: a finite test, then contains(). A local object in each hot loop (no callbacks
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

  /// Bits of the lanes (of those in `lanes`) holding a finite point inside the region.
  FEELER_ALWAYS_INLINE unsigned inside(const PointBlock& b, unsigned lanes) {
    if constexpr (std::same_as<S, float> && requires {
                    { region_.contains(b) } -> std::same_as<Mask4>;
                  }) {
      const Float4 zero = 0.0f;  // x * 0 is 0 exactly for finite x, NaN otherwise
      const Mask4 finite = b.x * zero == zero && b.y * zero == zero && b.z * zero == zero;
      const Mask4 in = finite && region_.contains(b);
      block_points_ += static_cast<std::size_t>(std::countr_one(lanes));
      count_lanes(block_finite_, finite);
      count_lanes(block_inside_, in);
      return bits(in);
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

  /// Adds the counts of a scan over other points of the same cloud.
  void merge(const RegionScan& o) {
    kept_ += o.kept_, non_finite_ += o.non_finite_, outside_ += o.outside_;
    block_points_ += o.block_points_;
    block_finite_ += o.block_finite_;
    block_inside_ += o.block_inside_;
  }

  template <PointCloud C>
  FilterCounts counts(const C&) const {
    FilterCounts c{
        .input = kept_ + non_finite_ + outside_, .kept = kept_, .non_finite = non_finite_, .outside = outside_};
    const std::size_t finite = lane_sum(block_finite_), in = lane_sum(block_inside_);
    c.input += block_points_;
    c.kept += in;
    c.non_finite += block_points_ - finite;
    c.outside += finite - in;
    return c;
  }

 private:
  const R region_;  // a copy: regions are small, and a temporary region must not dangle
  std::size_t kept_ = 0, non_finite_ = 0, outside_ = 0;
  std::size_t block_points_ = 0;
  Int4 block_finite_ = 0, block_inside_ = 0;
};

/// The front end of every frame, for a sphere and for the agent's reach above the ground: one
/// squared distance decides. It is <= r^2 only for finite points (NaN never compares true), so
/// points inside need no separate finite test, and the rest are split into outside / non-finite
/// without a branch. R is the region (Sphere or ReachAboveGround), the half-space test is on
/// for the second.
template <class R, class S>
class BallScan {
  static constexpr bool above_ground = !std::same_as<R, Sphere<S>>;

 public:
  explicit BallScan(const R& region) : region_(region) {
    validate_region(region);
    const Sphere<S>& ball = reach_of(region);  // of the argument: a reference into *this would let the scan escape
    cx_ = ball.center.x(), cy_ = ball.center.y(), cz_ = ball.center.z(), r2_ = ball.radius_m * ball.radius_m;
    if constexpr (above_ground) {
      plane_ = {region.ground.up.x(), region.ground.up.y(), region.ground.up.z(), region.min_along_up()};
    }
  }

  bool inside(const Point3<S>& p) {
    constexpr S max = std::numeric_limits<S>::max();
    // Scalar arithmetic: Eigen's (p - c).squaredNorm() on a 3-vector measured slower here.
    const S dx = p.x() - cx_, dy = p.y() - cy_, dz = p.z() - cz_;
    const S d2 = dx * dx + dy * dy + dz * dz;
    bool in = d2 <= r2_;
    if constexpr (above_ground) in = in && (plane_.ux * p.x() + plane_.uy * p.y()) + plane_.uz * p.z() > plane_.min_up;
    if (in) return ++kept_, true;
    outside_ += d2 <= max;           // finite and outside
    infinite_distance_ += d2 > max;  // Inf somewhere, or finite but so far out that d2 overflows
    ++rejected_;                     // NaN lands in neither: it is what remains
    return false;
  }

  /// The same test on four lanes; padding lanes beyond `lanes` are NaN and land in no count.
  FEELER_ALWAYS_INLINE unsigned inside(const PointBlock& b, unsigned lanes) requires std::same_as<S, float> {
    const Float4 dx = b.x - cx_, dy = b.y - cy_, dz = b.z - cz_;
    const Float4 d2 = dx * dx + dy * dy + dz * dz;
    Mask4 in = d2 <= r2_;
    if constexpr (above_ground) in = in && (plane_.ux * b.x + plane_.uy * b.y) + plane_.uz * b.z > plane_.min_up;
    count_lanes(block_kept_, in);
    count_lanes(block_finite_distance_, d2 <= std::numeric_limits<float>::max());
    block_max_distance_ = simd::max_or_second(d2, block_max_distance_);  // a NaN d2 leaves it unchanged
    block_points_ += static_cast<std::size_t>(std::countr_one(lanes));
    return bits(in);
  }

  /// Adds the counts of a scan over other points of the same cloud.
  FEELER_ALWAYS_INLINE void merge(const BallScan& o) {
    kept_ += o.kept_, outside_ += o.outside_, infinite_distance_ += o.infinite_distance_, rejected_ += o.rejected_;
    block_points_ += o.block_points_;
    block_kept_ += o.block_kept_;
    block_finite_distance_ += o.block_finite_distance_;
    block_max_distance_ = simd::max_or_second(block_max_distance_, o.block_max_distance_);
  }

  /// Always inline: an out-of-line call would take the scan's address, and its counters would
  /// then have to live in memory throughout the loop before it.
  template <PointCloud C>
  FEELER_ALWAYS_INLINE FilterCounts counts(const C& cloud) const {
    std::size_t kept = kept_, rejected = rejected_, outside = outside_, infinite_distance = infinite_distance_;
    const std::size_t block_kept = lane_sum(block_kept_);
    kept += block_kept;
    rejected += block_points_ - block_kept;
    outside += lane_sum(block_finite_distance_) - block_kept;
    infinite_distance += bits(block_max_distance_ > std::numeric_limits<float>::max());
    FilterCounts c{.input = kept + rejected, .kept = kept, .non_finite = rejected - outside, .outside = outside};
    if (infinite_distance > 0) {  // rare: split those exactly in a second pass
      c.non_finite = c.outside = 0;
      for (std::size_t i = 0; i < feeler::size(cloud); ++i) {
        const Point3<S> p = feeler::point(cloud, i);
        if (!p.allFinite())
          ++c.non_finite;
        else if (!region_.contains(p))
          ++c.outside;
      }
    }
    return c;
  }

  /// The ball every kept point lies in.
  const Sphere<S>& reach() const { return reach_of(region_); }
  static const Sphere<S>& reach_of(const R& region) {
    if constexpr (above_ground)
      return region.reach;
    else
      return region;
  }

 private:
  const R region_;
  S cx_, cy_, cz_, r2_;
  struct HalfSpace {
    S ux = 0, uy = 0, uz = 0, min_up = 0;  ///< keep up . p > min_up
  };
  struct Nothing {};
  // Only the agent's region has the plane: a sphere's scan stays as small as it was (a larger
  // object measured its loop counters moved from registers to memory).
  [[no_unique_address]] std::conditional_t<above_ground, HalfSpace, Nothing> plane_;
  std::size_t kept_ = 0, outside_ = 0, infinite_distance_ = 0, rejected_ = 0;
  std::size_t block_points_ = 0;
  Int4 block_kept_ = 0, block_finite_distance_ = 0;
  Float4 block_max_distance_ = 0.0f;
};

template <class S>
class RegionScan<Sphere<S>, S> : public BallScan<Sphere<S>, S> {
 public:
  using BallScan<Sphere<S>, S>::BallScan;
};

template <class S>
class RegionScan<ReachAboveGround<S>, S> : public BallScan<ReachAboveGround<S>, S> {
 public:
  using BallScan<ReachAboveGround<S>, S>::BallScan;
};

}  // namespace detail
}  // namespace feeler
