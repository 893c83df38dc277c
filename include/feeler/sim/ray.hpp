// Analytic ray-primitive intersection for the simulated camera, antenna and robot.
// Written by hand: Eigen has only ray-plane (ParametrizedLine), and no dependency we use offers
// boxes, finite cylinders and ellipsoids.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include <Eigen/Core>

#include "feeler/sim/shapes.hpp"

namespace feeler::sim {

/// Points origin + t * direction; `direction` need not be unit (t is then in its units,
/// e.g. depth when direction.z() == 1).
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
};

namespace detail {
/// Smallest root >= t_min of a t^2 + 2 b t + c = 0 (a > 0), if any.
inline std::optional<double> first_root(double a, double b, double c, double t_min) {
  const double disc = b * b - a * c;
  if (disc < 0 || a <= 0) return std::nullopt;
  const double s = std::sqrt(disc);
  const double t0 = (-b - s) / a, t1 = (-b + s) / a;
  if (t0 >= t_min) return t0;
  if (t1 >= t_min) return t1;
  return std::nullopt;
}
inline std::optional<double> closer(std::optional<double> a, std::optional<double> b) {
  if (!a) return b;
  if (!b) return a;
  return std::min(*a, *b);
}
}  // namespace detail

// Each function returns the first surface crossing at t >= t_min: entering a solid from outside,
// or leaving it when the origin is inside.

inline std::optional<double> intersect(const Ray& ray, const Plane& p, double t_min = 0) {
  const double dn = ray.direction.dot(p.normal);
  if (dn == 0) return std::nullopt;  // parallel: never crosses
  const double t = (p.point - ray.origin).dot(p.normal) / dn;
  return t >= t_min ? std::optional<double>(t) : std::nullopt;
}

inline std::optional<double> intersect(const Ray& ray, const Ellipsoid& e, double t_min = 0) {
  // In the ellipsoid's scaled frame it is the unit sphere; t is preserved by the linear map.
  const Eigen::Vector3d inv_r = e.radii_m.cwiseInverse();
  const Eigen::Vector3d o = (e.rotation.transpose() * (ray.origin - e.center)).cwiseProduct(inv_r);
  const Eigen::Vector3d d = (e.rotation.transpose() * ray.direction).cwiseProduct(inv_r);
  return detail::first_root(d.squaredNorm(), o.dot(d), o.squaredNorm() - 1.0, t_min);
}

inline std::optional<double> intersect(const Ray& ray, const Box& b, double t_min = 0) {
  // Slab method in box coordinates.
  const Eigen::Vector3d o = b.rotation.transpose() * (ray.origin - b.center);
  const Eigen::Vector3d d = b.rotation.transpose() * ray.direction;
  double t_near = -std::numeric_limits<double>::infinity(), t_far = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double h = b.half_extents_m[i];
    if (d[i] == 0) {
      if (std::abs(o[i]) > h) return std::nullopt;
      continue;
    }
    double t0 = (-h - o[i]) / d[i], t1 = (h - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return std::nullopt;
  }
  if (t_near >= t_min) return t_near;
  if (t_far >= t_min) return t_far;
  return std::nullopt;
}

inline std::optional<double> intersect(const Ray& ray, const Cylinder& c, double t_min = 0) {
  const Eigen::Vector3d w = ray.origin - c.center;
  const double wa = w.dot(c.axis), da = ray.direction.dot(c.axis);
  const Eigen::Vector3d wp = w - wa * c.axis, dp = ray.direction - da * c.axis;
  const double r2 = c.radius_m * c.radius_m, h = c.half_length_m;
  std::optional<double> best;
  // Side: |wp + t dp| = r, kept where the axial coordinate lies within the caps.
  const double a = dp.squaredNorm();
  if (a > 0) {
    const double b = wp.dot(dp), cc = wp.squaredNorm() - r2, disc = b * b - a * cc;
    if (disc >= 0) {
      const double s = std::sqrt(disc);
      for (double t : {(-b - s) / a, (-b + s) / a}) {
        if (t >= t_min && std::abs(wa + t * da) <= h) best = detail::closer(best, t);
      }
    }
  }
  // Caps: axial coordinate = +-h, kept inside the disc.
  if (da != 0) {
    for (double side : {-h, h}) {
      const double t = (side - wa) / da;
      if (t >= t_min && (wp + t * dp).squaredNorm() <= r2) best = detail::closer(best, t);
    }
  }
  return best;
}

inline std::optional<double> intersect(const Ray& ray, const Shape& shape, double t_min = 0) {
  return std::visit([&](const auto& s) { return intersect(ray, s, t_min); }, shape);
}

}  // namespace feeler::sim
