// The haptic interaction planner (paper II.E-F): score the object's points,
// keep the good ones at least 5 cm apart, cut below max(floor, alpha c), order them rightmost
// first then nearest, shift each 5 cm toward the centroid, and convert to joint targets.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "feeler/antenna/kinematics.hpp"
#include "feeler/cloud/region.hpp"
#include "feeler/cloud/transform.hpp"
#include "feeler/core/execution.hpp"
#include "feeler/planner/detail/best_first.hpp"
#include "feeler/planner/detail/spacing_grid.hpp"
#include "feeler/planner/ordering.hpp"
#include "feeler/planner/plan.hpp"
#include "feeler/planner/scoring.hpp"

namespace feeler {

template <std::floating_point S = float>
class HapticPlanner {
 public:
  using Settings = PlannerSettings<S>;
  /// The agent hands it its ground (agent/slots.hpp, ProbePlanner): heights above the plane it crops above.
  static constexpr bool takes_ground = true;
  /// That overload takes the agent's execution policy last (core/execution.hpp, ProbePlanner).
  static constexpr bool takes_execution = true;

  HapticPlanner() : HapticPlanner(Settings{}) {}
  explicit HapticPlanner(const Settings& settings, const AntennaKinematics& kinematics = AntennaKinematics{})
      : settings_(settings), kinematics_(kinematics) {
    validate(settings_);
    // Reachable points lie within extension_max_m + shift_m of the joint; their spacing cells
    // must fit 32-bit indices.
    const double reach_m = kinematics_.settings().extension_max_m + double(settings_.shift_m);
    FEELER_CHECK(settings_.spacing_m == 0 || reach_m / double(settings_.spacing_m) < 1e9, "HapticPlanner",
                 "extension_max_m / spacing_m is too large for the spacing grid");
  }

  const Settings& settings() const { return settings_; }
  const AntennaKinematics& kinematics() const { return kinematics_; }

  /// Candidates per chunk of the inverse kinematics ahead of the greedy pass (core/execution.hpp).
  static constexpr std::size_t kCandidatesPerChunk = 512;

  /// Plan for an object given in the antenna frame A, with the memory's recall confidence c in
  /// [0, 1] (0: probe everything above the floor). Non-finite points, and finite ones with a
  /// |coordinate| above kMaxPlannerCoordinateM (their arithmetic would overflow), are dropped and
  /// counted (points.non_finite, points.outside): the plan of the others is as without them.
  /// Ties in score, x or distance go to the smaller input index.
  template <PointCloud C>
  requires std::same_as<scalar_t<C>, S> Plan<S> plan(const C& object_A, S confidence)
  const { return plan(object_A, level_ground_A(settings_), confidence); }

  /// The same with the heights taken above `ground_A`, the ground plane in A (the agent's, per frame). `exec`
  /// runs the scoring's neighbour counts and the candidates' inverse kinematics (core/execution.hpp): the plan
  /// is the same for every policy.
  template <PointCloud C, ExecutionPolicy E = Sequential>
  requires std::same_as<scalar_t<C>, S> Plan<S> plan(const C& object_A, const GroundPlane<S>& ground_A, S confidence,
                                                     const E& exec = {})
  const {
    FEELER_CHECK(ground_A.up.allFinite() && std::isfinite(ground_A.offset_m), "HapticPlanner::plan",
                 "the ground plane must be finite");
    FEELER_CHECK(std::isfinite(confidence) && confidence >= 0 && confidence <= 1, "HapticPlanner::plan",
                 "confidence must lie in [0, 1]");
    FEELER_CHECK(feeler::size(object_A) < kNoIndex, "HapticPlanner::plan", "object has 2^32-1 points or more");
    Plan<S> out;
    out.confidence = confidence;
    out.cutoff = std::max(settings_.score_floor, settings_.alpha * confidence);

    Cloud<S> points;
    std::vector<std::uint32_t> input_index;
    points.reserve(feeler::size(object_A));
    input_index.reserve(feeler::size(object_A));
    const Box<S> scored{Point3<S>::Constant(S(-kMaxPlannerCoordinateM)),
                        Point3<S>::Constant(S(kMaxPlannerCoordinateM))};
    out.points = detail::visit_inside(object_A, scored, [&](std::size_t i, const Point3<S>& p) {
      points.push_back(p);
      input_index.push_back(static_cast<std::uint32_t>(i));
    });
    if (points.empty()) return out;

    const PointScores<S> scores = score_points(points, settings_, ground_A, exec);
    out.centroid_A = scores.centroid_A;

    // Every point best first, once: the candidates are the prefix at or above the cutoff, and the cut
    // list (best first, ties to the smaller input index) is their cuts in this order, then the rest.
    const std::vector<std::uint32_t> ranked = detail::best_first(scores.total);
    std::size_t below = 0;  // the first point below the cutoff
    while (below < ranked.size() && scores.total[ranked[below]] >= out.cutoff) ++below;
    out.cut.reserve(points.size());

    // Each candidate's shifted target and its inverse kinematics are its own: computed ahead, run by `exec`.
    std::vector<Point3<S>> shifted(below);
    std::vector<IkResult> solved(below);
    exec.for_each_chunk(below, kCandidatesPerChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t k = begin; k < end; ++k) {
        shifted[k] = shift_toward(points[ranked[k]], scores.centroid_A, settings_.shift_m);
        solved[k] = kinematics_.inverse(shifted[k]);
      }
    });

    // Greedy in score order. Reachability first, so an unreachable point never crowds out a
    // reachable neighbour; then the spacing against the targets accepted so far.
    detail::SpacingGrid<S> spacing(settings_.spacing_m);
    {  // the reachable candidates' box (only they reach the spacing): its cells found without hashing when small
      Point3<S> lo = Point3<S>::Constant(std::numeric_limits<S>::max()), hi = -lo;
      for (std::size_t k = 0; k < below; ++k)
        if (solved[k].ok()) lo = lo.cwiseMin(points[ranked[k]]), hi = hi.cwiseMax(points[ranked[k]]);
      if ((lo.array() <= hi.array()).all()) spacing.bound(lo, hi);
    }
    std::vector<ProbeTarget<S>> accepted;
    std::uint32_t at_centroid = kNoIndex;
    for (std::size_t k = 0; k < below; ++k) {
      const std::uint32_t j = ranked[k];
      const Point3<S>& p = points[j];
      auto cut = [&](CutReason reason, Reach reach, std::uint32_t conflict) {
        out.cut.push_back({input_index[j], p, scores.total[j], reason, reach, conflict});
      };
      const IkResult& ik = solved[k];
      if (!ik.ok()) {
        cut(CutReason::Unreachable, ik.reach, kNoIndex);
        continue;
      }
      if (const std::uint32_t c = spacing.conflict(p); c != VoxelTable::npos) {
        cut(CutReason::TooClose, Reach::Ok, accepted[c].index);
        continue;
      }
      const bool lands_on_centroid = shifted[k] == scores.centroid_A;
      if (lands_on_centroid && at_centroid != kNoIndex) {
        cut(CutReason::SameTarget, Reach::Ok, at_centroid);
        continue;
      }
      if (lands_on_centroid) at_centroid = input_index[j];
      spacing.insert(p);
      accepted.push_back({input_index[j], p, shifted[k], ik.target, scores.total[j], scores.height[j],
                          scores.centroid[j], scores.density[j]});
    }
    for (std::size_t k = below; k < ranked.size(); ++k) {
      const std::uint32_t j = ranked[k];
      out.cut.push_back({input_index[j], points[j], scores.total[j], CutReason::BelowCutoff, Reach::Ok, kNoIndex});
    }

    std::vector<Point3<S>> positions;
    std::vector<std::uint32_t> keys;
    for (const auto& t : accepted) {
      positions.push_back(t.position_A);
      keys.push_back(t.index);
    }
    for (std::uint32_t k : rightmost_then_nearest(positions, keys)) out.targets.push_back(accepted[k]);
    if (!out.targets.empty()) {
      // Paper Fig. 5: "the antenna stretches to the distance of the furthest interaction point
      // then follows the plan"; it stretches pointing at the first target.
      JointTarget approach = out.targets.front().joints;
      for (const auto& t : out.targets) approach.extension_m = std::max(approach.extension_m, t.joints.extension_m);
      out.approach = approach;
    }
    return out;
  }

  /// Plan for an object given in the camera frame C; indices still refer to `object_C`.
  template <PointCloud C>
  requires std::same_as<scalar_t<C>, S> Plan<S> plan(const C& object_C, const Isometry3<S>& T_antenna_camera,
                                                     S confidence)
  const {
    FEELER_CHECK(T_antenna_camera.matrix().allFinite(), "HapticPlanner::plan",
                 "T_antenna_camera has non-finite entries");
    Cloud<S> object_A(feeler::size(object_C));
    for (std::size_t i = 0; i < object_A.size(); ++i) object_A[i] = T_antenna_camera * feeler::point(object_C, i);
    return plan(object_A, confidence);  // non-finite points stay non-finite, dropped there
  }

  /// The same with the heights taken above `ground_C`, the ground plane in C: the agent's camera geometry, so
  /// that planner and agent share one ground (joint_height_m is then not used).
  template <PointCloud C, ExecutionPolicy E = Sequential>
  requires std::same_as<scalar_t<C>, S> Plan<S> plan(const C& object_C, const Isometry3<S>& T_antenna_camera,
                                                     const GroundPlane<S>& ground_C, S confidence, const E& exec = {})
  const {
    FEELER_CHECK(T_antenna_camera.matrix().allFinite(), "HapticPlanner::plan",
                 "T_antenna_camera has non-finite entries");
    Cloud<S> object_A(feeler::size(object_C));
    for (std::size_t i = 0; i < object_A.size(); ++i) object_A[i] = T_antenna_camera * feeler::point(object_C, i);
    return plan(object_A, ground_in(T_antenna_camera, ground_C), confidence, exec);
  }

  /// `ground_C` in A: heights are frame-free, so up_A = R up_C and offset_A = offset_C - up_A . t.
  static GroundPlane<S> ground_in(const Isometry3<S>& T_antenna_camera, const GroundPlane<S>& ground_C) {
    const Point3<S> up_A = T_antenna_camera.linear() * ground_C.up;
    return {up_A, ground_C.offset_m - up_A.dot(T_antenna_camera.translation())};
  }

 private:
  Settings settings_;
  AntennaKinematics kinematics_;
};

}  // namespace feeler
