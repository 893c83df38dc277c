// Which xy rectangle of the camera frame the descriptor grid covers (paper II.C).
// The paper's grid follows the object (bounding box); a fixed window makes absolute size and position count.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdio>
#include <string>

#include "feeler/core/check.hpp"

namespace feeler {

/// A closed axis-aligned rectangle in the camera xy-plane (x right, y down), metres.
struct XyRect {
  double x_min_m = 0;
  double x_max_m = 0;
  double y_min_m = 0;
  double y_max_m = 0;
  bool contains(double x, double y) const { return x >= x_min_m && x <= x_max_m && y >= y_min_m && y <= y_max_m; }
};

/// A grid window policy. `needs_point_bounds` says whether rect() reads the points' bounding box (it costs a
/// pass over the cloud); rect() gets that box (or an empty rect when not needed) and returns the grid's extent.
/// Points outside the returned rect are clipped and counted, never silently dropped.
/// `w.id()` names the window in the descriptor's layout id.
template <class W>
concept GridWindow = requires(const W& w, const XyRect& bounds) {
  { W::needs_point_bounds } -> std::convertible_to<bool>;
  {w.validate()};
  { w.rect(bounds) } -> std::same_as<XyRect>;
  { w.id() } -> std::convertible_to<std::string>;
};

/// The paper's grid: the object's own xy bounding box, so the descriptor describes shape, not size or position.
struct BoundingBoxWindow {
  static constexpr bool needs_point_bounds = true;
  void validate() const {}
  XyRect rect(const XyRect& point_bounds) const { return point_bounds; }
  std::string id() const { return "bounding_box"; }
};

/// A fixed camera-frame rectangle: a larger object fills more bins. Not in the paper; the defaults (1.6 m x 1.4 m)
/// give 10 cm square bins on the paper's 16 x 14 grid (the paper calls its bins "small squared" regions).
struct FixedWindow {
  double x_min_m = -0.8;
  double x_max_m = 0.8;
  double y_min_m = -0.7;  ///< top edge (y points down)
  double y_max_m = 0.7;

  static constexpr bool needs_point_bounds = false;
  void validate() const {
    FEELER_CHECK(std::isfinite(x_min_m) && std::isfinite(x_max_m) && std::isfinite(y_min_m) && std::isfinite(y_max_m),
                 "FixedWindow", "x_min_m, x_max_m, y_min_m and y_max_m must be finite");
    FEELER_CHECK(x_min_m < x_max_m, "FixedWindow", "x_min_m must be smaller than x_max_m");
    FEELER_CHECK(y_min_m < y_max_m, "FixedWindow", "y_min_m must be smaller than y_max_m");
  }
  XyRect rect(const XyRect&) const { return {x_min_m, x_max_m, y_min_m, y_max_m}; }
  std::string id() const {
    char buf[160];
    std::snprintf(buf, sizeof buf, "fixed(%.17g,%.17g,%.17g,%.17g)", x_min_m, x_max_m, y_min_m, y_max_m);
    return buf;
  }
};

}  // namespace feeler
