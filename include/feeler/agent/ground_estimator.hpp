// The ground under the robot, per frame: a RANSAC plane through the frame's points near the expected
// ground, its normal within a cone around the last plane's (a robot's ground changes slowly), with the
// last plane (or the fixed camera geometry) kept when no plane is found. Not in the paper, whose robot
// assumes flat ground in front of a level camera; on a slope or with a pitched camera that assumption
// turns ground into object.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "feeler/cloud/region.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"
#include "feeler/geometry/plane_model.hpp"
#include "feeler/geometry/ransac.hpp"

namespace feeler {

/// Why a frame's ground is what it is.
enum class GroundSource {
  Fitted,  ///< this frame's plane
  Prior,   ///< no plane found in this frame: the last fitted plane, or the fixed geometry before any
};

inline const char* to_string(GroundSource s) { return s == GroundSource::Fitted ? "fitted" : "prior"; }

template <std::floating_point S = float>
struct GroundEstimate {
  GroundPlane<S> plane;  ///< in the camera frame
  GroundSource source = GroundSource::Prior;
  std::size_t candidates = 0;  ///< sampled points near the expected ground
  std::size_t inliers = 0;     ///< of the fitted plane (0 for the prior)
  double tilt_rad = 0;         ///< between this plane's up and the fixed geometry's
};

struct GroundEstimatorSettings {
  /// Planes tilted more than this from the last one are not ground (walls, an object's flank). 20 degrees:
  /// the slopes of 5-15 degrees the tests drive pass, a wall (90) does not.
  double max_tilt_rad = 0.35;
  /// Candidates lie within band_m + tan(max_tilt_rad) x range of the last plane: a slope of max_tilt_rad
  /// beginning under the robot stays inside.
  double band_m = 0.10;
  double inlier_distance_m = 0.02;  ///< Kinect axial noise is about 1 cm at 2 m
  /// The frame is read at a stride giving about this many points (an organised frame's rows stay covered).
  std::size_t sampled_points = 8000;
  std::size_t min_inliers = 300;  ///< fewer: no plane (the prior stays)
  double min_inlier_ratio = 0.3;  ///< of the candidates; ground fills the lower part of a forward camera
  std::size_t max_iterations = 200;
  std::uint64_t seed = 1;  ///< the RANSAC draws: the same frame gives the same plane
};

template <std::floating_point S = float>
class GroundEstimator {
 public:
  using Settings = GroundEstimatorSettings;

  /// `fixed` is the camera geometry's ground (a level camera at its height): the first prior, and what
  /// reset() returns to.
  explicit GroundEstimator(const GroundPlane<S>& fixed, const Settings& s = {})
      : s_(validated(s)),
        fixed_(fixed),
        prior_(fixed),
        ransac_({.inlier_threshold = s.inlier_distance_m,
                 .confidence = 0.99,
                 .max_iterations = s.max_iterations,
                 .min_inliers = s.min_inliers,
                 .min_inlier_ratio = s.min_inlier_ratio}) {
    FEELER_CHECK(fixed.up.allFinite() && std::abs(double(fixed.up.norm()) - 1) < 1e-4 && std::isfinite(fixed.offset_m),
                 "GroundEstimator", "the fixed ground needs a finite unit up and a finite offset");
  }

  const Settings& settings() const { return s_; }
  const GroundPlane<S>& prior() const { return prior_; }

  /// A new place (or a robot set down elsewhere): back to the fixed geometry.
  void reset() { prior_ = fixed_; }

  /// The ground of `frame_C`; a fitted plane becomes the next frame's prior.
  template <PointCloud C>
  GroundEstimate<S> estimate(const C& frame_C) {
    const std::size_t n = feeler::size(frame_C);
    const std::size_t stride = std::max<std::size_t>(1, n / s_.sampled_points);
    const Eigen::Vector3d up = prior_.up.template cast<double>();
    const double slope = std::tan(s_.max_tilt_rad);
    candidates_.clear();
    for (std::size_t i = 0; i < n; i += stride) {
      const Eigen::Vector3d p = feeler::point(frame_C, i).template cast<double>();
      if (!p.allFinite()) continue;
      const double h = up.dot(p) + double(prior_.offset_m);
      if (std::abs(h) <= s_.band_m + slope * p.norm()) candidates_.push_back(p.cast<S>());
    }
    GroundEstimate<S> out;
    out.plane = prior_;
    out.candidates = candidates_.size();
    const TiltLimitedPlaneModel<S> model(candidates_, up, s_.max_tilt_rad);
    const auto found = ransac_.run(model, s_.seed);
    if (found.found()) {
      prior_ = {found.model->up.template cast<S>(), S(found.model->offset_m)};
      out.plane = prior_;
      out.source = GroundSource::Fitted;
      out.inliers = found.inliers.size();
    }
    const double c = double(out.plane.up.dot(fixed_.up)) / double(out.plane.up.norm() * fixed_.up.norm());
    out.tilt_rad = std::acos(std::clamp(c, -1.0, 1.0));
    return out;
  }

 private:
  static const Settings& validated(const Settings& s) {
    const char* where = "GroundEstimatorSettings";
    FEELER_CHECK(std::isfinite(s.max_tilt_rad) && s.max_tilt_rad > 0 && s.max_tilt_rad < 1.5, where,
                 "max_tilt_rad must lie in (0, 1.5)");
    FEELER_CHECK(std::isfinite(s.band_m) && s.band_m >= 0, where, "band_m must be finite and >= 0");
    FEELER_CHECK(s.sampled_points >= 3, where, "sampled_points must be >= 3");
    return s;  // inlier_distance_m, min_inliers, min_inlier_ratio, max_iterations: Ransac checks them
  }

  Settings s_;
  GroundPlane<S> fixed_;
  GroundPlane<S> prior_;
  Ransac ransac_;
  std::vector<Point3<S>> candidates_;  // reused between frames
};

}  // namespace feeler
