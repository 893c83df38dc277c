// Settings of the haptic planner (paper II.E scoring and spacing, II.F cutoff and shift), with
// the paper's values where it gives them and documented defaults where it does not.
#pragma once

#include <cmath>
#include <concepts>

#include "feeler/cloud/region.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

/// The largest |coordinate| (m) the planner scores. Beyond it squared distances overflow float
/// (two points 1e20 m apart made every score NaN); no object an antenna touches is 1000 km away.
inline constexpr double kMaxPlannerCoordinateM = 1e6;

/// Score of an object point p (paper II.E): C = a C_h + b C_d + g C_rho, each parcel in [0, 1]:
///   C_h   = 1 - h / h_max, h = max(0, joint_height_m - y_A) the height above the ground and
///           h_max its maximum over the object (C_h = 1 everywhere when h_max = 0): the linear
///           inverse of height, scaled by the object's own top so the ground scores 1, the top 0.
///   C_d   = 1 - d / d_max, d = |p - centroid| and d_max its maximum over the object (1 when
///           d_max = 0): the linear inverse of distance, scaled the same way.
///   C_rho = n / n_max, n = points closer than neighbor_radius_m (p itself included) and n_max
///           its maximum over the object (the thesis' M_nn).
/// Heights come from a ground plane: the agent passes its own (estimated per frame, or its fixed camera
/// geometry), so agent and planner share one; joint_height_m defines the level ground of the calls without one
/// (A must then be level for joint_height_m - y to be a height).
template <std::floating_point S = float>
struct PlannerSettings {
  S weight_height = S(0.3);       ///< a; paper: weights "defined empirically", values not given
  S weight_centroid = S(0.3);     ///< b; not in the paper
  S weight_density = S(0.4);      ///< g; not in the paper (density leads: it marks rigid cores)
  S joint_height_m = S(0.3);      ///< pan-tilt joint above the ground; not in the paper (bumper level)
  S neighbor_radius_m = S(0.05);  ///< r_n of C_rho; not in the paper (matches the 5 cm spacing)
  S spacing_m = S(0.05);          ///< paper II.E: no two targets closer than 5 cm; 0 disables
  S score_floor = S(0.5);         ///< ours, not in the paper (docs/deviations.md): Table I's lowest band starts at 0.5
  /// Paper II.F: cutoff alpha * c, alpha "empirically defined" and not given. Ours: 1 for the memory's calibrated
  /// confidence, so a recall of confidence c keeps the targets scoring at least c (above the floor); the demo's
  /// paper agent uses 0.8, also ours.
  S alpha = S(1.0);
  S shift_m = S(0.05);  ///< paper II.F: targets move 5 cm toward the centroid
};

template <class S>
void validate(const PlannerSettings<S>& s) {
  const char* where = "PlannerSettings";
  const bool weights_ok = std::isfinite(s.weight_height) && std::isfinite(s.weight_centroid) &&
                          std::isfinite(s.weight_density) && s.weight_height >= 0 && s.weight_centroid >= 0 &&
                          s.weight_density >= 0;
  FEELER_CHECK(weights_ok, where, "weight_height, weight_centroid and weight_density must be finite and >= 0");
  const double sum = double(s.weight_height) + double(s.weight_centroid) + double(s.weight_density);
  FEELER_CHECK(std::abs(sum - 1.0) <= 1e-5, where, "weight_height + weight_centroid + weight_density must sum to 1");
  FEELER_CHECK(std::isfinite(s.joint_height_m) && s.joint_height_m >= 0, where, "joint_height_m must be finite, >= 0");
  FEELER_CHECK(std::isfinite(s.neighbor_radius_m) && s.neighbor_radius_m > 0, where,
               "neighbor_radius_m must be finite and > 0");
  FEELER_CHECK(std::isfinite(s.spacing_m) && s.spacing_m >= 0, where, "spacing_m must be finite and >= 0");
  FEELER_CHECK(s.score_floor >= 0 && s.score_floor <= 1, where, "score_floor must lie in [0, 1]");
  FEELER_CHECK(std::isfinite(s.alpha) && s.alpha >= 0, where, "alpha must be finite and >= 0");
  FEELER_CHECK(std::isfinite(s.shift_m) && s.shift_m >= 0, where, "shift_m must be finite and >= 0");
}

/// The level ground joint_height_m below the joint, in A: height = joint_height_m - y.
template <class S>
GroundPlane<S> level_ground_A(const PlannerSettings<S>& s) {
  return GroundPlane<S>::level(s.joint_height_m);
}

}  // namespace feeler
