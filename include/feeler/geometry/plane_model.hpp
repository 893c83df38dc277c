// A plane for Ransac (geometry/ransac.hpp) whose normal stays within a cone around a prior "up":
// the ground under a robot, never a wall or an object's flank.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <span>

#include <Eigen/Eigenvalues>

#include "feeler/cloud/region.hpp"
#include "feeler/cloud/transform.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

/// Params: GroundPlane<double> (unit `up`, height = up . p + offset_m); distance: |height|.
template <std::floating_point S = float>
class TiltLimitedPlaneModel {
 public:
  using Params = GroundPlane<double>;
  static constexpr std::size_t sample_size = 3;

  /// `points` must outlive the model; hypotheses tilted more than max_tilt_rad from `prior_up` are refused.
  TiltLimitedPlaneModel(std::span<const Point3<S>> points, const Eigen::Vector3d& prior_up, double max_tilt_rad)
      : points_(points), prior_up_(prior_up.normalized()), min_cos_(std::cos(max_tilt_rad)) {
    FEELER_CHECK(prior_up.allFinite() && prior_up.norm() > 0, "TiltLimitedPlaneModel",
                 "prior_up must be finite, not 0");
    FEELER_CHECK(std::isfinite(max_tilt_rad) && max_tilt_rad >= 0 && max_tilt_rad < 1.5707963267948966,
                 "TiltLimitedPlaneModel", "max_tilt_rad must lie in [0, pi/2)");
  }

  std::size_t size() const { return points_.size(); }

  std::optional<Params> fit(std::span<const std::uint32_t> sample) const {
    const Eigen::Vector3d a = at(sample[0]), b = at(sample[1]), c = at(sample[2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double norm = n.norm();
    if (!(norm > 1e-12)) return std::nullopt;  // collinear
    return oriented(n / norm, a);
  }

  double distance(const Params& plane, std::size_t i) const { return std::abs(plane.height(at(i))); }

  /// Least squares: the inliers' centroid and their covariance's smallest eigenvector.
  std::optional<Params> refine(const Params&, std::span<const std::uint32_t> inliers) const {
    if (inliers.size() < 3) return std::nullopt;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::uint32_t i : inliers) mean += at(i);
    mean /= double(inliers.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::uint32_t i : inliers) {
      const Eigen::Vector3d d = at(i) - mean;
      cov.noalias() += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    if (eig.info() != Eigen::Success) return std::nullopt;
    return oriented(eig.eigenvectors().col(0), mean);  // eigenvalues ascend
  }

 private:
  Eigen::Vector3d at(std::size_t i) const { return points_[i].template cast<double>(); }

  /// The plane through `p` with normal `n` turned to face prior_up, or nullopt beyond the tilt limit.
  std::optional<Params> oriented(Eigen::Vector3d n, const Eigen::Vector3d& p) const {
    if (n.dot(prior_up_) < 0) n = -n;
    if (n.dot(prior_up_) < min_cos_) return std::nullopt;
    return Params{n, -n.dot(p)};
  }

  std::span<const Point3<S>> points_;
  Eigen::Vector3d prior_up_;
  double min_cos_;
};

}  // namespace feeler
