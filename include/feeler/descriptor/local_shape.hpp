// The eigenvalue features of a point's neighbourhood (Lalonde et al., "Natural terrain classification
// using three-dimensional ladar data for ground robot mobility", J. Field Robotics 2006): how linear
// (stems, poles, wires), surface-like (walls, rocks, car bodies) or scattered (foliage) it is, and how
// vertical its normal and its principal direction are. The local-geometry descriptor histograms them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Eigenvalues>

#include "feeler/cloud/radius_grid.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

/// One neighbourhood, eigenvalues l1 >= l2 >= l3 of its covariance, e1 and e3 their eigenvectors.
struct LocalShape {
  std::uint32_t neighbors = 0;  ///< points within the radius, the point itself included
  /// Enough neighbours (>= min_neighbors) that are not all at one place (l1 > 0); otherwise every feature is 0.
  bool valid = false;
  float linearity = 0;              ///< (l1 - l2) / l1
  float surfaceness = 0;            ///< (l2 - l3) / l1
  float scatter = 0;                ///< l3 / l1; the three sum to 1
  float normal_verticality = 0;     ///< |e3 . up|: 1 on level ground, 0 on a wall; cos of the tilt of a plane
  float principal_verticality = 0;  ///< |e1 . up|: 1 along a pole, 0 along a rail
};

/// Accumulates a neighbourhood in double, relative to a reference point near it (no cancellation at range).
class NeighborhoodSums {
 public:
  explicit NeighborhoodSums(const Eigen::Vector3d& reference) : ref_(reference) {}
  void add(const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - ref_;
    ++n_;
    sum_ += d;
    // The upper triangle in six scalars: Eigen's 3x3 outer product went through the stack here and stalled on
    // store forwarding (62% of the descriptor's neighbourhood loop, measured with perf).
    xx_ += d.x() * d.x(), xy_ += d.x() * d.y(), xz_ += d.x() * d.z();
    yy_ += d.y() * d.y(), yz_ += d.y() * d.z(), zz_ += d.z() * d.z();
  }
  std::uint32_t count() const { return n_; }

  /// The features; `min_neighbors` as in LocalShape::valid. Eigen's closed-form 3x3 solver, in double
  /// (Eigen documents about 1e-3 relative error for computeDirect in float).
  LocalShape shape(std::size_t min_neighbors) const {
    LocalShape s;
    s.neighbors = n_;
    if (n_ < min_neighbors || n_ == 0) return s;
    const Eigen::Vector3d mean = sum_ / n_;
    Eigen::Matrix3d outer;
    outer << xx_, xy_, xz_, xy_, yy_, yz_, xz_, yz_, zz_;
    const Eigen::Matrix3d cov = outer / n_ - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(cov);
    const Eigen::Vector3d l = eig.eigenvalues().cwiseMax(0.0);  // ascending: l3, l2, l1
    // A neighbourhood of one repeated point (or a cancelled covariance) has no shape.
    if (!(l(2) > 1e-12 * std::max(1.0, (xx_ + yy_ + zz_) / n_))) return s;
    s.valid = true;
    s.linearity = static_cast<float>((l(2) - l(1)) / l(2));
    s.surfaceness = static_cast<float>((l(1) - l(0)) / l(2));
    s.scatter = static_cast<float>(l(0) / l(2));
    // Up is -y in the levelled ground frame; the sign of an eigenvector is arbitrary, so |cos|.
    s.normal_verticality = static_cast<float>(std::min(1.0, std::abs(eig.eigenvectors().col(0).y())));
    s.principal_verticality = static_cast<float>(std::min(1.0, std::abs(eig.eigenvectors().col(2).y())));
    return s;
  }

 private:
  Eigen::Vector3d ref_;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
  double xx_ = 0, xy_ = 0, xz_ = 0, yy_ = 0, yz_ = 0, zz_ = 0;
  std::uint32_t n_ = 0;
};

/// The exact features of every point of `points` (all finite), its neighbourhood being every point within
/// `radius_m` of it: the reference the descriptor's downsampled computation is tested against.
template <std::floating_point S>
std::vector<LocalShape> local_shapes(const Cloud<S>& points, S radius_m, std::size_t min_neighbors) {
  FEELER_CHECK(min_neighbors >= 3, "local_shapes", "min_neighbors must be >= 3 (a plane needs three points)");
  const RadiusGrid<S> grid(points, radius_m);
  std::vector<LocalShape> out;
  out.reserve(points.size());
  for (const auto& q : points) {
    NeighborhoodSums sums(q.template cast<double>());
    grid.for_each_within(q, [&](std::uint32_t j, S) { sums.add(points[j].template cast<double>()); });
    out.push_back(sums.shape(min_neighbors));
  }
  return out;
}

}  // namespace feeler
