// Sphere fits behind SphereModel (paper II.B's spheroid end effector): exact through 4 points, and
// least squares (algebraic start, then Gauss-Newton on the geometric distance). Eigen has neither.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/simd.hpp"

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

/// The points of a refit in double, one array per axis, about their mean (for conditioning).
struct CentredPoints {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<double> x, y, z;
  std::size_t size() const { return x.size(); }
};

template <class PointAt>
CentredPoints centred(const PointAt& point, std::span<const std::uint32_t> idx) {
  CentredPoints c;
  c.x.resize(idx.size()), c.y.resize(idx.size()), c.z.resize(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Vector3d p = point(idx[k]).template cast<double>();
    c.x[k] = p.x(), c.y[k] = p.y(), c.z[k] = p.z();
    c.mean += p;
  }
  c.mean /= double(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) c.x[k] -= c.mean.x(), c.y[k] -= c.mean.y(), c.z[k] -= c.mean.z();
  return c;
}

/// Sums of K per-point terms: f(x, y, z, sums) adds point (x, y, z)'s terms to sums[0..K). The
/// points go two at a time in simd::Double2 lanes (SSE2's packed doubles: half the instructions
/// of scalar code, which is throughput-bound here), an odd last one as doubles.
template <std::size_t K, class F>
std::array<double, K> sum_terms(const CentredPoints& p, F&& f) {
  using simd::Double2;
  std::array<Double2, K> pairs;
  pairs.fill(Double2(0.0));
  std::array<double, K> sums{};
  std::size_t i = 0;
  for (; i + 2 <= p.size(); i += 2) {
    f(Double2(&p.x[i], simd::stdx::element_aligned), Double2(&p.y[i], simd::stdx::element_aligned),
      Double2(&p.z[i], simd::stdx::element_aligned), pairs);
  }
  if (i < p.size()) f(p.x[i], p.y[i], p.z[i], sums);
  for (std::size_t k = 0; k < K; ++k) sums[k] += pairs[k][0] + pairs[k][1];
  return sums;
}

/// v where len > 0, else 0 (a point at the centre has no gradient and is left out).
inline double where_positive(double len, double v) { return len > 0 ? v : 0.0; }
inline simd::Double2 where_positive(const simd::Double2& len, simd::Double2 v) {
  simd::stdx::where(!(len > 0.0), v) = 0.0;
  return v;
}

/// A symmetric 4x4 from its lower triangle's 10 entries, row by row: (0,0), (1,0), (1,1), ...
inline Eigen::Matrix4d symmetric4(double a00, double a10, double a11, double a20, double a21, double a22, double a30,
                                  double a31, double a32, double a33) {
  Eigen::Matrix4d m;
  m << a00, a10, a20, a30, a10, a11, a21, a31, a20, a21, a22, a32, a30, a31, a32, a33;
  return m;
}

/// Least-squares sphere through points[idx]: the algebraic fit (linear in centre and
/// r^2 - |c|^2, about the centroid for conditioning) started Gauss-Newton on sum (|p - c| - r)^2.
/// With known_radius > 0, only the centre moves (0: the radius is fitted too; a plain double, as
/// GCC 12 warns of an optional<double> read uninitialized once this is inlined). nullopt when
/// the points do not fix a sphere. `point(i)` returns data point i (any Point3 scalar). All in
/// double; the points are copied once, centred, so each pass reads packed arrays.
template <class PointAt>
std::optional<SphereD> sphere_least_squares(const PointAt& point, std::span<const std::uint32_t> idx,
                                            double known_radius, const SphereD& start, int gauss_newton_steps = 6) {
  const bool known = known_radius > 0;
  if (idx.size() < (known ? 3u : 4u)) return std::nullopt;
  const CentredPoints q = centred(point, idx);
  const double n = double(idx.size());

  SphereD sphere = start;
  {  // algebraic: 2 q . c + d = |q|^2, q = p - mean, d = r^2 - |c|^2; rows (2q, 1)
    const auto s = sum_terms<13>(q, [](auto x, auto y, auto z, auto& a) {
      const auto qq = x * x + y * y + z * z;
      a[0] += x * x, a[1] += x * y, a[2] += y * y, a[3] += x * z, a[4] += y * z, a[5] += z * z;
      a[6] += x, a[7] += y, a[8] += z, a[9] += x * qq, a[10] += y * qq, a[11] += z * qq, a[12] += qq;
    });
    const Eigen::Matrix4d ata =
        symmetric4(4 * s[0], 4 * s[1], 4 * s[2], 4 * s[3], 4 * s[4], 4 * s[5], 2 * s[6], 2 * s[7], 2 * s[8], n);
    const Eigen::Vector4d atb(2 * s[9], 2 * s[10], 2 * s[11], s[12]);
    const Eigen::LDLT<Eigen::Matrix4d> ldlt(ata);
    const Eigen::Vector4d x = ldlt.solve(atb);
    const double r2 = x[3] + x.head<3>().squaredNorm();
    if (ldlt.info() == Eigen::Success && x.allFinite() && r2 > 0) sphere = {q.mean + x.head<3>(), std::sqrt(r2)};
  }
  if (known) sphere.radius_m = known_radius;

  for (int step = 0; step < gauss_newton_steps; ++step) {
    // J rows d(|p-c| - r)/d(c, r) = (-u, -1), u the unit vector from c to p: J^T J and J^T res
    // from the sums of u u^T, u, u res, res and the count.
    const Eigen::Vector3d c = sphere.center - q.mean;
    const double r = sphere.radius_m;
    const auto s = sum_terms<14>(q, [&](auto x, auto y, auto z, auto& a) {
      using std::sqrt;
      const auto dx = x - c.x(), dy = y - c.y(), dz = z - c.z();
      const auto len = sqrt(dx * dx + dy * dy + dz * dz);
      const auto inv = where_positive(len, 1 / len);
      const auto ux = dx * inv, uy = dy * inv, uz = dz * inv, res = where_positive(len, len - r);
      a[0] += ux * ux, a[1] += ux * uy, a[2] += uy * uy, a[3] += ux * uz, a[4] += uy * uz, a[5] += uz * uz;
      a[6] += ux, a[7] += uy, a[8] += uz, a[9] += ux * res, a[10] += uy * res, a[11] += uz * res, a[12] += res;
      a[13] += where_positive(len, decltype(len)(1.0));
    });
    const Eigen::Matrix4d jtj = symmetric4(s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8], s[13]);
    const Eigen::Vector4d jtr(-s[9], -s[10], -s[11], -s[12]);
    Eigen::Vector4d delta = Eigen::Vector4d::Zero();
    if (known) {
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
