// Sphere fits behind SphereModel (paper II.B's spheroid end effector): exact through 4 points, and
// least squares (algebraic start, then Gauss-Newton on the geometric distance). Eigen has neither.
#pragma once

#include <cmath>
#include <optional>
#include <span>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include "feeler/cloud/traits.hpp"

namespace feeler::detail {

struct SphereD {
  Eigen::Vector3d center;
  double radius_m;
};

/// The sphere through 4 points; nullopt when they are (nearly) coplanar. Relative to the first
/// point, |q_i - c'|^2 = |c'|^2 gives the linear system 2 q_i . c' = |q_i|^2 (well conditioned
/// in float input too, as no |p|^2 of metre-scale coordinates is formed).
template <class S>
std::optional<SphereD> sphere_through(const Point3<S>& p0, const Point3<S>& p1, const Point3<S>& p2,
                                      const Point3<S>& p3) {
  const Eigen::Vector3d o = p0.template cast<double>();
  Eigen::Matrix3d q;
  q.row(0) = (p1.template cast<double>() - o).transpose();
  q.row(1) = (p2.template cast<double>() - o).transpose();
  q.row(2) = (p3.template cast<double>() - o).transpose();
  const double det = q.determinant();
  // Coplanar when the spanned volume is tiny next to the edge lengths (a scale-free test).
  const double scale = q.row(0).norm() * q.row(1).norm() * q.row(2).norm();
  if (!(std::abs(det) > 1e-6 * scale)) return std::nullopt;
  const Eigen::Vector3d b = 0.5 * q.rowwise().squaredNorm();
  const Eigen::Vector3d c = q.inverse() * b;
  if (!c.allFinite()) return std::nullopt;
  return SphereD{o + c, c.norm()};
}

/// Least-squares sphere through points[idx]: the algebraic fit (linear in centre and
/// r^2 - |c|^2, about the centroid for conditioning) started Gauss-Newton on sum (|p - c| - r)^2.
/// With known_radius, only the centre moves. nullopt when the points do not fix a sphere.
template <class S>
std::optional<SphereD> sphere_least_squares(std::span<const Point3<S>> points, std::span<const std::uint32_t> idx,
                                            std::optional<double> known_radius, const SphereD& start,
                                            int gauss_newton_steps = 6) {
  if (idx.size() < (known_radius ? 3u : 4u)) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::uint32_t i : idx) mean += points[i].template cast<double>();
  mean /= double(idx.size());

  SphereD sphere = start;
  {  // algebraic: 2 q . c + d = |q|^2, q = p - mean, d = r^2 - |c|^2
    Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
    Eigen::Vector4d atb = Eigen::Vector4d::Zero();
    for (std::uint32_t i : idx) {
      const Eigen::Vector3d q = points[i].template cast<double>() - mean;
      const Eigen::Vector4d row(2 * q.x(), 2 * q.y(), 2 * q.z(), 1);
      ata.selfadjointView<Eigen::Lower>().rankUpdate(row);
      atb += row * q.squaredNorm();
    }
    const Eigen::LDLT<Eigen::Matrix4d> ldlt(ata);  // reads the lower triangle, the one filled
    const Eigen::Vector4d x = ldlt.solve(atb);
    const double r2 = x[3] + x.head<3>().squaredNorm();
    if (ldlt.info() == Eigen::Success && x.allFinite() && r2 > 0) sphere = {mean + x.head<3>(), std::sqrt(r2)};
  }
  if (known_radius) sphere.radius_m = *known_radius;

  for (int step = 0; step < gauss_newton_steps; ++step) {
    Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
    Eigen::Vector4d jtr = Eigen::Vector4d::Zero();
    for (std::uint32_t i : idx) {
      const Eigen::Vector3d d = points[i].template cast<double>() - sphere.center;
      const double len = d.norm();
      if (len == 0) continue;                                                 // a point at the centre has no gradient
      const Eigen::Vector4d j(-d.x() / len, -d.y() / len, -d.z() / len, -1);  // d(|p-c| - r)/d(c, r)
      jtj.selfadjointView<Eigen::Lower>().rankUpdate(j);
      jtr += j * (len - sphere.radius_m);
    }
    Eigen::Vector4d delta = Eigen::Vector4d::Zero();
    if (known_radius) {
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(jtj.topLeftCorner<3, 3>());
      delta.head<3>() = -ldlt.solve(jtr.head<3>());
      if (ldlt.info() != Eigen::Success) return std::nullopt;
    } else {
      const Eigen::LDLT<Eigen::Matrix4d> ldlt(jtj);
      delta = -ldlt.solve(jtr);
      if (ldlt.info() != Eigen::Success) return std::nullopt;
    }
    if (!delta.allFinite()) return std::nullopt;
    sphere.center += delta.head<3>();
    sphere.radius_m += delta[3];
    if (delta.norm() < 1e-6) break;  // converged: 1 um, far below any depth sensor's noise
  }
  if (!sphere.center.allFinite() || !(sphere.radius_m > 0)) return std::nullopt;
  return sphere;
}

}  // namespace feeler::detail
