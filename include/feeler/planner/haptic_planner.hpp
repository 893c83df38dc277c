// The haptic interaction planner (paper II.E-F): score the object's points,
// keep the good ones at least 5 cm apart, cut below max(floor, alpha c), order them rightmost
// first then nearest, shift each 5 cm toward the centroid, and convert to joint targets.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <thread>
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

  /// Candidates per chunk of the reach tests ahead of the greedy pass (core/execution.hpp).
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
  /// runs the scoring's neighbour counts and the candidates' reach tests (core/execution.hpp): the plan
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

    // Greedy in score order. Reachability first, so an unreachable point never crowds out a
    // reachable neighbour; then the spacing against the targets accepted so far.
    detail::SpacingGrid<S> spacing(settings_.spacing_m);
    {  // a box around every reachable candidate (only they reach the spacing): its cells found without hashing
      // when small. They lie within extension_max_m + shift_m of the joint, A's origin (extension_max_m from it
      // once shifted, by at most shift_m), give or take a few roundings of S: 1e-5 of that covers them.
      const double bound_m = (kinematics_.settings().extension_max_m + double(settings_.shift_m)) * (1 + 1e-5);
      const S reach_m = std::nextafter(S(bound_m), std::numeric_limits<S>::max());
      Point3<S> lo = Point3<S>::Constant(std::numeric_limits<S>::max()), hi = -lo;
      for (std::size_t j = 0; j < points.size(); ++j)
        if (scores.total[j] >= out.cutoff) lo = lo.cwiseMin(points[j]), hi = hi.cwiseMax(points[j]);
      lo = lo.cwiseMax(Point3<S>::Constant(-reach_m)), hi = hi.cwiseMin(Point3<S>::Constant(reach_m));
      if ((lo.array() <= hi.array()).all()) spacing.bound(lo, hi);
    }
    // Each candidate's reach (its shifted target's, AntennaKinematics::reach) is its own, computed in chunks that the
    // greedy pass takes in order as they are done: `exec`'s other workers compute them ahead of it, claiming chunks
    // from a counter, and the pass claims one itself whenever the chunk it needs is not done. It waits only for a chunk
    // another task has claimed, which that task finishes without waiting: a policy that runs its tasks one after the
    // other cannot deadlock, and one thread computes them all in order. Which thread computes a chunk changes nothing
    // in it. The candidates that pass the spacing, a few, have their shifted target and joints computed by the pass:
    // the same function of the same point, so the same values, where every candidate's joints ahead took four times
    // as long.
    std::vector<Reach> reaches(below);
    // Each reachable candidate's spacing cell, found ahead too, when the cells are dense (else by the pass).
    const bool dense = spacing.dense();
    std::vector<std::uint32_t> cell(dense ? below : 0);  // < kDenseCells
    const std::size_t chunks = detail::chunk_count(below, kCandidatesPerChunk);
    const auto done = std::make_unique<std::atomic<bool>[]>(chunks);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    const auto solve = [&](std::size_t c) {
      const std::size_t end = std::min(below, (c + 1) * kCandidatesPerChunk);
      for (std::size_t k = c * kCandidatesPerChunk; k < end; ++k) {
        reaches[k] = kinematics_.reach(shift_toward(points[ranked[k]], scores.centroid_A, settings_.shift_m));
        if (dense && reaches[k] == Reach::Ok)
          cell[k] = static_cast<std::uint32_t>(spacing.dense_cell(points[ranked[k]]));
      }
      done[c].store(true, std::memory_order_release);
    };
    const auto claim = [&] {  // one chunk nobody has claimed, if any is left; false when none is
      const std::size_t c = next.fetch_add(1, std::memory_order_relaxed);
      if (c >= chunks) return false;
      solve(c);
      return true;
    };
    std::vector<ProbeTarget<S>> accepted;
    const auto greedy = [&] {
      // Views held in the pass's own registers: the vectors are shared with the other tasks, and a view of them
      // need not be read again after every push_back.
      const std::span<const std::uint32_t> rank(ranked), input(input_index);
      const std::span<const Point3<S>> at(points);
      const std::span<const Reach> reach_of(reaches);
      const std::span<const S> total(scores.total);
      std::uint32_t at_centroid = kNoIndex;
      for (std::size_t k = 0; k < below; ++k) {
        if (k % kCandidatesPerChunk == 0)
          while (!done[k / kCandidatesPerChunk].load(std::memory_order_acquire)) {
            if (failed.load(std::memory_order_relaxed)) return;  // the policy rethrows the other task's error
            if (!claim()) std::this_thread::yield();             // claimed by another task, not done yet
          }
        const std::uint32_t j = rank[k];
        const Point3<S>& p = at[j];
        auto cut = [&](CutReason reason, Reach reach, std::uint32_t conflict) {
          out.cut.push_back({input[j], p, total[j], reason, reach, conflict});
        };
        if (reach_of[k] != Reach::Ok) {
          cut(CutReason::Unreachable, reach_of[k], kNoIndex);
          continue;
        }
        const std::uint32_t c = dense ? spacing.conflict_in(cell[k], p) : spacing.conflict(p);
        if (c != VoxelTable::npos) {
          cut(CutReason::TooClose, Reach::Ok, accepted[c].index);
          continue;
        }
        // reach() said reachable and is inverse()'s answer; checked all the same, before the spacing takes the target
        // (its ids are `accepted`'s): where multiply-adds are fused, the two inlined copies of shift_toward may round
        // differently, and a target must be within the limits.
        const Point3<S> target = shift_toward(p, scores.centroid_A, settings_.shift_m);
        const IkResult ik = kinematics_.inverse(target);
        if (!ik.ok()) {
          cut(CutReason::Unreachable, ik.reach, kNoIndex);
          continue;
        }
        const bool lands_on_centroid = target == scores.centroid_A;
        if (lands_on_centroid && at_centroid != kNoIndex) {
          cut(CutReason::SameTarget, Reach::Ok, at_centroid);
          continue;
        }
        if (lands_on_centroid) at_centroid = input[j];
        if (dense)
          spacing.insert_in(cell[k], p);
        else
          spacing.insert(p);
        accepted.push_back(
            {input[j], p, target, ik.target, total[j], scores.height[j], scores.centroid[j], scores.density[j]});
      }
    };
    // Task 0 is the greedy pass, the others compute ahead. With one worker, or one chunk, every chunk is
    // computed first: the one-thread loops stay as tight as before.
    const std::size_t tasks =
        chunks < 2 ? 1 : std::clamp<std::size_t>(static_cast<std::size_t>(exec.workers()), 1, chunks + 1);
    if (tasks == 1)
      while (claim()) {
      }
    exec.for_each_chunk(tasks, 1, [&](std::size_t task, std::size_t, std::size_t) {
      try {  // a task that fails stops the others' claims and the pass
        if (task == 0) return greedy();
        while (!failed.load(std::memory_order_relaxed) && claim()) {
        }
      } catch (...) {
        failed.store(true, std::memory_order_relaxed);
        throw;
      }
    });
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
