// The haptic plan (paper II.E-F): ordered probe targets with the scores that chose them, the
// candidates that were cut and why, and the Fig. 5 approach move that opens the probe.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "feeler/antenna/kinematics.hpp"
#include "feeler/cloud/filter.hpp"

namespace feeler {

inline constexpr std::uint32_t kNoIndex = UINT32_MAX;

template <class S>
struct ProbeTarget {
  std::uint32_t index = kNoIndex;  ///< of the object point in the planner's input cloud
  Point3<S> surface_point_A;       ///< the object point itself
  Point3<S> position_A;            ///< where the tip is sent: the point moved toward the centroid
  JointTarget joints;              ///< inverse kinematics of position_A, within the limits
  S score = 0;                     ///< C = a C_h + b C_d + g C_rho
  S height_score = 0;              ///< C_h
  S centroid_score = 0;            ///< C_d
  S density_score = 0;             ///< C_rho
};

enum class CutReason {
  BelowCutoff,  ///< score < max(score_floor, alpha * confidence)
  TooClose,     ///< closer than spacing_m to a better-scored target (`conflict`)
  Unreachable,  ///< its shifted position has no joint target (`reach` says why)
  SameTarget,   ///< shifted onto the centroid, where a better-scored target already goes (`conflict`)
};

inline const char* to_string(CutReason r) {
  switch (r) {
    case CutReason::BelowCutoff:
      return "score below the cutoff";
    case CutReason::TooClose:
      return "too close to a better target";
    case CutReason::Unreachable:
      return "unreachable";
    case CutReason::SameTarget:
      return "same target as a better one";
  }
  return "unknown";
}

template <class S>
struct CutCandidate {
  std::uint32_t index = kNoIndex;  ///< of the point in the planner's input cloud
  Point3<S> point_A;               ///< the object point
  S score = 0;                     ///< its C
  CutReason reason = CutReason::BelowCutoff;
  Reach reach = Reach::Ok;            ///< Unreachable: why
  std::uint32_t conflict = kNoIndex;  ///< TooClose, SameTarget: input index of the better target
};

template <class S>
struct Plan {
  std::vector<ProbeTarget<S>> targets;  ///< in execution order: rightmost first, then nearest
  std::optional<JointTarget> approach;  ///< Fig. 5: point at the first target, stretch to the furthest range
  std::vector<CutCandidate<S>> cut;     ///< every finite point that is not a target, best score first
  Point3<S> centroid_A = Point3<S>::Zero();
  S confidence = 0;  ///< the recall confidence c the plan was made for
  S cutoff = 0;      ///< max(score_floor, alpha * c)
  /// Input points: kept = scored, non_finite = dropped, outside = finite but beyond
  /// kMaxPlannerCoordinateM, dropped.
  FilterCounts points;

  bool empty() const { return targets.empty(); }
  std::size_t cut_count(CutReason r) const {
    return static_cast<std::size_t>(
        std::count_if(cut.begin(), cut.end(), [r](const auto& c) { return c.reason == r; }));
  }
};

}  // namespace feeler
