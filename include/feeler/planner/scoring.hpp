// Interaction score of every object point (paper II.E): C = a C_h + b C_d + g C_rho, with the
// three parcels kept so a user or a plot can explain a score (normalisations: settings.hpp).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "feeler/cloud/neighbor_count.hpp"
#include "feeler/cloud/region.hpp"
#include "feeler/core/execution.hpp"
#include "feeler/planner/settings.hpp"

namespace feeler {

/// Per-point parcels and total, parallel to the scored cloud, plus the object-wide normalisers.
template <class S>
struct PointScores {
  std::vector<S> total;                      ///< C, in [0, 1]
  std::vector<S> height;                     ///< C_h
  std::vector<S> centroid;                   ///< C_d
  std::vector<S> density;                    ///< C_rho
  std::vector<std::uint32_t> neighbors;      ///< n: points within neighbor_radius_m, itself included
  Point3<S> centroid_A = Point3<S>::Zero();  ///< mean of the points
  S max_height_m = 0;                        ///< h_max
  S max_centroid_distance_m = 0;             ///< d_max
  std::uint32_t max_neighbors = 0;           ///< n_max
};

/// Scores `points` (in A, all finite with |coordinates| <= kMaxPlannerCoordinateM; see crop), their heights
/// above `ground_A` (the ground plane in A). Empty input gives empty scores. `exec` runs the neighbour counts
/// (core/execution.hpp): the scores are the same for every policy.
template <class S, ExecutionPolicy E = Sequential>
PointScores<S> score_points(const Cloud<S>& points, const PlannerSettings<S>& s, const GroundPlane<S>& ground_A,
                            const E& exec = {}) {
  validate(s);
  PointScores<S> out;
  const std::size_t n = points.size();
  if (n == 0) return out;
  for (const auto& p : points) {
    FEELER_CHECK(p.allFinite() && double(p.cwiseAbs().maxCoeff()) <= kMaxPlannerCoordinateM, "score_points",
                 "points must be finite with |coordinates| <= 1e6 m (filter them first)");
  }

  Eigen::Vector3d sum = Eigen::Vector3d::Zero();  // double: exact for any realistic object
  for (const auto& p : points) sum += p.template cast<double>();
  out.centroid_A = (sum / double(n)).template cast<S>();

  out.height.resize(n);
  out.centroid.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.height[i] = std::max(S(0), ground_A.height(points[i]));  // below-ground noise counts as ground
    out.centroid[i] = (points[i] - out.centroid_A).norm();
    out.max_height_m = std::max(out.max_height_m, out.height[i]);
    out.max_centroid_distance_m = std::max(out.max_centroid_distance_m, out.centroid[i]);
  }

  out.neighbors = radius_neighbor_counts(points, s.neighbor_radius_m, exec).counts;
  out.max_neighbors = *std::max_element(out.neighbors.begin(), out.neighbors.end());

  const S inv_h = out.max_height_m > 0 ? S(1) / out.max_height_m : S(0);
  const S inv_d = out.max_centroid_distance_m > 0 ? S(1) / out.max_centroid_distance_m : S(0);
  const S inv_n = S(1) / S(out.max_neighbors);  // >= 1: every point counts itself
  out.density.resize(n);
  out.total.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.height[i] = std::clamp(S(1) - out.height[i] * inv_h, S(0), S(1));
    out.centroid[i] = std::clamp(S(1) - out.centroid[i] * inv_d, S(0), S(1));
    out.density[i] = std::min(S(1), S(out.neighbors[i]) * inv_n);
    out.total[i] = std::clamp(
        s.weight_height * out.height[i] + s.weight_centroid * out.centroid[i] + s.weight_density * out.density[i], S(0),
        S(1));
  }
  return out;
}

/// The same over level ground joint_height_m below the joint (A level: height = joint_height_m - y).
template <class S>
PointScores<S> score_points(const Cloud<S>& points, const PlannerSettings<S>& s) {
  return score_points(points, s, level_ground_A(s));
}

}  // namespace feeler
