// The part of a frame the agent assesses (paper II.C): within the antenna's reach and above the ground.
#pragma once

#include <concepts>

#include "feeler/cloud/filter.hpp"

namespace feeler {

/// A Region (cloud/filter.hpp): inside the ball of radius reach_m around the antenna joint, and at
/// least ground_clearance_m above the ground plane y = ground_y_m of the level camera frame (y down).
template <std::floating_point S = float>
struct ReachAboveGround {
  Sphere<S> reach{Point3<S>::Zero(), S(1)};
  S ground_y_m = S(0.3);
  S ground_clearance_m = S(0.02);

  bool contains(const Point3<S>& p) const { return reach.contains(p) && p.y() < ground_y_m - ground_clearance_m; }
};

}  // namespace feeler
