// The scene check: does a frame fit the geometry the agent assumes (a ground plane under an object that
// stands within reach)? Not in the paper, whose robot assumes flat ground in front of a level camera. When
// the assumption fails (a table top, a pitched camera without estimate_ground, a wall filling the view)
// the crop turns the scene into one large "object" whose descriptor means nothing, and a confident recall
// of it would be a confident mistake; the agent then never acts from memory (agent/agent.hpp).
//
// The ground, by its source:
//   - the fixed plane (no estimate_ground): Confirmed when the frame shows a level surface on it: at least
//     min_ground_points of the sampled points within on_ground_m of it, spread at least min_ground_spread_m
//     across their narrowest direction in the plane (a line of points, such as the bottom row of the image
//     crossing a table or a wall's foot, is not a surface), their fitted normal within max_ground_tilt_rad
//     of the plane's up, and at most max_below_share of the sampled points more than below_ground_m under it
//     (a camera pitched or a floor lower than assumed puts the scene under the plane). Else NotSeen.
//   - the estimate (estimate_ground): Estimated when this frame's plane was fitted; FellBack when no plane
//     was found and the prior (the last plane, or the fixed geometry) stands in: not this frame's ground.
// The object fills the reach when, of the directions (view cells of cell_rad) in which the frame has points,
// at least max_filled_share hold object voxels on the reach's boundary (within boundary_band_m of the sphere):
// the crop then cuts a surface that goes on beyond the reach, rather than holding an object within it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "feeler/agent/ground_estimator.hpp"
#include "feeler/agent/view_cells.hpp"
#include "feeler/cloud/region.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

/// How the frame's ground was found.
enum class GroundCheck {
  Confirmed,  ///< the fixed plane, seen as a level surface in this frame
  Estimated,  ///< estimate_ground: this frame's fitted plane
  FellBack,   ///< estimate_ground: no plane in this frame, the prior stands in
  NotSeen,    ///< the fixed plane: no level surface on it in this frame
};

inline const char* to_string(GroundCheck g) {
  switch (g) {
    case GroundCheck::Confirmed:
      return "confirmed";
    case GroundCheck::Estimated:
      return "estimated";
    case GroundCheck::FellBack:
      return "fell back to the prior";
    case GroundCheck::NotSeen:
      return "not seen";
  }
  return "unknown";
}

/// Not in the paper; the defaults and what they separate are in docs/decisions.md "The scene check".
struct SceneCheckSettings {
  std::size_t sampled_points = 8000;  ///< the frame is read at a stride giving about this many points
  double on_ground_m = 0.02;          ///< nearer the plane: on it (the ground estimator's inlier distance)
  std::size_t min_ground_points = 50;
  double min_ground_spread_m = 0.02;   ///< sd across the points' narrowest in-plane direction
  double max_ground_tilt_rad = 0.175;  ///< 10 degrees between their fitted normal and the plane's up
  double below_ground_m = 0.05;        ///< deeper under the plane: below the ground
  double max_below_share = 0.05;       ///< of the sampled points
  double boundary_band_m = 0.03;       ///< nearer the reach's sphere: on its boundary (3 voxels of 1 cm)
  double cell_rad = 0.07;              ///< view cells, about 4 degrees
  double max_filled_share = 0.5;       ///< of the view cells with points: more hold boundary voxels, it fills
  bool enabled = true;                 ///< false: every scene verified (the paper's agent)
};

/// The verdict on one frame (Decision::scene).
struct SceneCheck {
  bool verified = true;
  GroundCheck ground = GroundCheck::Confirmed;
  std::size_t sampled = 0;       ///< finite points read
  std::size_t on_ground = 0;     ///< of them, on the plane
  std::size_t below_ground = 0;  ///< of them, below it
  double ground_spread_m = 0;    ///< the on-plane points' sd across their narrowest in-plane direction
  double ground_tilt_rad = 0;    ///< between their fitted normal and the plane's up
  double filled_share = 0;       ///< of the view cells with points, those with object voxels on the reach's boundary
  bool fills_reach = false;
  std::string reason;  ///< why it is not verified (empty when it is)
};

template <std::floating_point S = float>
class SceneChecker {
 public:
  using Settings = SceneCheckSettings;

  explicit SceneChecker(const Settings& s = {}) : s_(validated(s)), view_(s_.cell_rad), cells_(view_.size()) {}
  const Settings& settings() const { return s_; }

  /// `frame_C` the whole frame, `region` the crop it was read with (its ground the frame's), `object_C` the object's
  /// voxel centroids, `estimate` the ground estimate when the agent made one.
  template <PointCloud C, PointCloud O>
  SceneCheck check(const C& frame_C, const ReachAboveGround<S>& region, const O& object_C,
                   const std::optional<GroundEstimate<S>>& estimate) {
    SceneCheck out;
    if (!s_.enabled) return out;
    const GroundPlane<S>& g = region.ground;
    const Eigen::Vector3d up = g.up.template cast<double>();
    const std::size_t n = feeler::size(frame_C);
    const std::size_t stride = std::max<std::size_t>(1, n / s_.sampled_points);
    std::fill(cells_.begin(), cells_.end(), 0);
    on_.clear();
    for (std::size_t i = 0; i < n; i += stride) {
      const Eigen::Vector3d p = feeler::point(frame_C, i).template cast<double>();
      if (!p.allFinite()) continue;
      ++out.sampled;
      const double h = up.dot(p) + double(g.offset_m);
      if (std::abs(h) <= s_.on_ground_m) on_.push_back(p);
      out.below_ground += h < -s_.below_ground_m;
      if (const int c = view_.cell(p); c >= 0) cells_[std::size_t(c)] |= 1;
    }
    out.on_ground = on_.size();
    measure_ground(up, out);
    if (estimate)
      out.ground = estimate->source == GroundSource::Fitted ? GroundCheck::Estimated : GroundCheck::FellBack;
    else
      out.ground = confirmed(out) ? GroundCheck::Confirmed : GroundCheck::NotSeen;

    const Eigen::Vector3d center = region.reach.center.template cast<double>();
    const double inner = double(region.reach.radius_m) - s_.boundary_band_m;
    for (std::size_t i = 0; i < feeler::size(object_C); ++i) {
      const Eigen::Vector3d p = feeler::point(object_C, i).template cast<double>();
      if ((p - center).norm() < inner) continue;
      if (const int c = view_.cell(p); c >= 0) cells_[std::size_t(c)] |= 2;
    }
    std::size_t seen = 0, filled = 0;
    for (unsigned char c : cells_) seen += (c & 1) != 0, filled += c == 3;
    out.filled_share = seen ? double(filled) / double(seen) : 0;
    out.fills_reach = out.filled_share >= s_.max_filled_share;

    out.verified = (out.ground == GroundCheck::Confirmed || out.ground == GroundCheck::Estimated) && !out.fills_reach;
    if (!out.verified) out.reason = reason(out);
    return out;
  }

 private:
  /// The on-plane points' spread across their narrowest in-plane direction and the tilt of their fitted normal.
  void measure_ground(const Eigen::Vector3d& up, SceneCheck& out) const {
    if (on_.size() < 3) return;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : on_) mean += p;
    mean /= double(on_.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : on_) cov += (p - mean) * (p - mean).transpose();
    cov /= double(on_.size());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);  // eigenvalues ascending
    out.ground_spread_m = std::sqrt(std::max(0.0, es.eigenvalues()(1)));
    out.ground_tilt_rad = std::acos(std::min(1.0, std::abs(es.eigenvectors().col(0).dot(up))));
  }

  bool confirmed(const SceneCheck& c) const {
    return c.on_ground >= s_.min_ground_points && c.ground_spread_m >= s_.min_ground_spread_m &&
           c.ground_tilt_rad <= s_.max_ground_tilt_rad &&
           double(c.below_ground) <= s_.max_below_share * double(c.sampled);
  }

  std::string reason(const SceneCheck& c) const {
    std::string r;
    const auto count = [&](std::size_t k) { return std::to_string(k) + " of " + std::to_string(c.sampled); };
    if (c.ground == GroundCheck::FellBack) r = "the ground estimate fell back to the prior (no plane in this frame)";
    if (c.ground == GroundCheck::NotSeen) {
      r = "the fixed ground is not seen: ";
      if (c.on_ground < s_.min_ground_points)
        r += count(c.on_ground) + " sampled points on it, fewer than min_ground_points";
      else if (c.ground_spread_m < s_.min_ground_spread_m)
        r += "the points on it form a line (spread " + std::to_string(c.ground_spread_m) + " m), not a surface";
      else if (c.ground_tilt_rad > s_.max_ground_tilt_rad)
        r += "the surface on it is tilted " + std::to_string(c.ground_tilt_rad) + " rad";
      else
        r += count(c.below_ground) + " sampled points below it";
    }
    if (c.fills_reach) {
      if (!r.empty()) r += "; ";
      r += "the object fills the reach (boundary voxels in " + std::to_string(c.filled_share) +
           " of the view, at least max_filled_share)";
    }
    return r;
  }

  static const Settings& validated(const Settings& s) {
    const char* where = "SceneCheckSettings";
    FEELER_CHECK(s.sampled_points >= 3, where, "sampled_points must be >= 3");
    FEELER_CHECK(std::isfinite(s.on_ground_m) && s.on_ground_m > 0, where, "on_ground_m must be finite and > 0");
    FEELER_CHECK(std::isfinite(s.min_ground_spread_m) && s.min_ground_spread_m >= 0, where,
                 "min_ground_spread_m must be finite and >= 0");
    FEELER_CHECK(s.max_ground_tilt_rad >= 0 && s.max_ground_tilt_rad <= 1.5707963267948966, where,
                 "max_ground_tilt_rad must lie in [0, pi/2]");
    FEELER_CHECK(std::isfinite(s.below_ground_m) && s.below_ground_m >= 0, where,
                 "below_ground_m must be finite and >= 0");
    FEELER_CHECK(s.max_below_share >= 0 && s.max_below_share <= 1, where, "max_below_share must lie in [0, 1]");
    FEELER_CHECK(std::isfinite(s.boundary_band_m) && s.boundary_band_m >= 0, where,
                 "boundary_band_m must be finite and >= 0");
    FEELER_CHECK(std::isfinite(s.cell_rad) && s.cell_rad >= 0.01 && s.cell_rad <= 0.5, where,
                 "cell_rad must lie in [0.01, 0.5]");
    FEELER_CHECK(s.max_filled_share > 0 && s.max_filled_share <= 1, where, "max_filled_share must lie in (0, 1]");
    return s;
  }

  Settings s_;
  ViewCells view_;                    // cells of cell_rad in the angles atan2(x, z) and atan2(y, z) ahead
  std::vector<unsigned char> cells_;  // per view cell: 1 the frame has points there, 2 object voxels on the boundary
  std::vector<Eigen::Vector3d> on_;   // the sampled points on the plane, reused between frames
};

}  // namespace feeler
