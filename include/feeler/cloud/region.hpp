// The regions the crops and the voxel grid keep (paper II.C: "drop all the 3D points that are
// out of the antenna's reach"): everywhere, a sphere, a box, and the agent's crop, the reach
// above a ground plane. Any type with contains(point) is a region too.
#pragma once

#include <cmath>
#include <concepts>

#include "feeler/cloud/point_block.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

// A region may also offer `Mask4 contains(const PointBlock&) const` (float only):
// the same test on four lanes, needing to be right only for finite lanes. The scans then take
// four points at a time; without it they call contains() per lane.

/// The region that keeps every finite point.
struct Everywhere {
  template <class S>
  constexpr bool contains(const Point3<S>&) const {
    return true;
  }
  Mask4 contains(const PointBlock&) const { return Mask4(true); }
};

/// Closed ball: |p - center| <= radius_m. The crops refuse a radius whose square is not finite.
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
  bool contains(const Point3<S>& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  Mask4 contains(const PointBlock& b) const requires std::same_as<S, float> {
    auto within = [](const detail::Float4& v, float lo, float hi) { return v >= lo && v <= hi; };
    return within(b.x, min.x(), max.x()) && within(b.y, min.y(), max.y()) && within(b.z, min.z(), max.z());
  }
};

/// A ground plane: its unit normal pointing up (away from the ground) and an offset, so that the
/// signed height of p above it is up . p + offset_m. The default is the level plane of the paper's
/// camera frame (y down), 0.3 m below the camera: y = 0.3.
template <std::floating_point S = float>
struct GroundPlane {
  Point3<S> up = Point3<S>(0, -1, 0);
  S offset_m = S(0.3);  ///< the origin's height above the plane

  /// The level plane y = ground_y_m of a camera frame with y down.
  static GroundPlane level(S ground_y_m) { return {Point3<S>(0, -1, 0), ground_y_m}; }
  /// up . p, summed as (x + y) + z: the same order in the scalar and the four-lane tests.
  S along_up(const Point3<S>& p) const { return (up.x() * p.x() + up.y() * p.y()) + up.z() * p.z(); }
  S height(const Point3<S>& p) const { return along_up(p) + offset_m; }
};

/// The agent's crop: inside the ball the antenna reaches and more than
/// ground_clearance_m above the ground plane. The height test is up . p > clearance - offset, so
/// the level plane decides exactly as y < ground_y_m - ground_clearance_m.
template <std::floating_point S = float>
struct ReachAboveGround {
  Sphere<S> reach{Point3<S>::Zero(), S(1)};
  GroundPlane<S> ground{};
  S ground_clearance_m = S(0.02);

  /// ground.along_up(p) must exceed this.
  S min_along_up() const { return ground_clearance_m - ground.offset_m; }
  bool contains(const Point3<S>& p) const { return reach.contains(p) && ground.along_up(p) > min_along_up(); }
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
  // The tests compare squared distances with radius_m^2: were it Inf, an infinite point (d^2 = Inf) would be inside.
  FEELER_CHECK(std::isfinite(s.radius_m * s.radius_m), "Sphere",
               "radius_m^2 must be finite (radius_m <= sqrt of the scalar's max, about 1.8e19 for float)");
}
template <class S>
void validate_region(const Box<S>& b) {
  FEELER_CHECK(b.min.allFinite() && b.max.allFinite(), "Box", "corners must be finite");
  FEELER_CHECK((b.min.array() <= b.max.array()).all(), "Box", "min must not exceed max on any axis");
}
template <class S>
void validate_region(const ReachAboveGround<S>& r) {
  validate_region(r.reach);
  const char* where = "ReachAboveGround";
  FEELER_CHECK(r.ground.up.allFinite() && std::abs(r.ground.up.norm() - S(1)) <= S(1e-4), where,
               "ground.up must be a unit vector");
  FEELER_CHECK(std::isfinite(r.ground.offset_m), where, "ground.offset_m must be finite");
  FEELER_CHECK(std::isfinite(r.ground_clearance_m) && r.ground_clearance_m >= 0, where,
               "ground_clearance_m must be finite and >= 0");
}
inline void validate_region(const Everywhere&) {}
template <class R>
void validate_region(const R&) {}  // user regions validate themselves
}  // namespace detail

}  // namespace feeler
