// Building blocks the object generators share: stems, leaves, bushes (paper III objects).
// In an object's local frame: x right, y down, z away from the robot, origin at the base centre.
// Every random draw is a named local of its own: C++ leaves the order of a call's arguments unspecified (gcc
// evaluates them right to left, clang left to right), and a draw inside an argument list would give each
// compiler a different world. The locals keep the order of earlier releases, so seeded worlds are unchanged.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "feeler/geometry/rotation.hpp"
#include "feeler/sim/detail/rng.hpp"
#include "feeler/sim/world.hpp"

namespace feeler::sim::detail {

/// A point `h` metres above the ground.
inline Eigen::Vector3d at(double x, double h, double z) { return {x, -h, z}; }

/// Unit direction tilted `tilt_rad` from straight up, leaning toward azimuth `az_rad` (about the vertical).
inline Eigen::Vector3d upward(double tilt_rad, double az_rad) {
  return {std::sin(tilt_rad) * std::cos(az_rad), -std::cos(tilt_rad), std::sin(tilt_rad) * std::sin(az_rad)};
}

/// Rotation taking the local y axis onto unit `dir` (for blades and tilted leaves).
inline Eigen::Matrix3d y_onto(const Eigen::Vector3d& dir) {
  return rotation_between<double>(Eigen::Vector3d::UnitY(), dir).toRotationMatrix();
}

inline Eigen::Matrix3d yaw(double rad) { return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

struct Builder {
  Rng rng;
  std::vector<Body> bodies;

  double u(double lo, double hi) { return rng.uniform(lo, hi); }
  double angle() { return rng.uniform(-std::numbers::pi, std::numbers::pi); }

  /// A direction tilted by a uniform angle in [lo, hi] rad from straight up, toward a uniform heading.
  Eigen::Vector3d tilted(double lo, double hi) {
    const double heading = angle(), tilt = u(lo, hi);
    return upward(tilt, heading);
  }

  /// A point on the ground, uniform in [x_lo, x_hi] x [z_lo, z_hi].
  Eigen::Vector3d on_ground(double x_lo, double x_hi, double z_lo, double z_hi) {
    const double z = u(z_lo, z_hi), x = u(x_lo, x_hi);
    return at(x, 0, z);
  }

  void cylinder(const Eigen::Vector3d& base, const Eigen::Vector3d& dir, double length_m, double radius_m, Material m) {
    bodies.push_back({Cylinder{base + dir * (0.5 * length_m), dir, radius_m, 0.5 * length_m}, m});
  }

  /// A stem from `base` along `dir`; returns its top.
  Eigen::Vector3d stem(const Eigen::Vector3d& base, const Eigen::Vector3d& dir, double length_m, double radius_m,
                       Material m = Material::Bendable) {
    cylinder(base, dir, length_m, radius_m, m);
    return base + dir * length_m;
  }

  /// A flat leaf (ellipsoid, thin along its local y) at `center`, turned every way a leaf hangs.
  void leaf(const Eigen::Vector3d& center, double length_m, double width_m, double thickness_m,
            Material m = Material::Bendable) {
    const double roll = u(-0.6, 0.6), pitch = u(-1.4, 1.4), heading = angle();
    const Eigen::Matrix3d R = yaw(heading) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                              Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    bodies.push_back({Ellipsoid{center, R, {0.5 * length_m, 0.5 * thickness_m, 0.5 * width_m}}, m});
  }

  /// `count` leaves spread along the upper part of the segment base -> top.
  void leaves_along(const Eigen::Vector3d& base, const Eigen::Vector3d& top, int count, double length_m, double width_m,
                    Material m = Material::Bendable) {
    for (int i = 0; i < count; ++i) {
      const Eigen::Vector3d c = base + (top - base) * u(0.4, 1.0);
      const double oz = u(-0.5, 0.5), oy = u(-0.2, 0.2), ox = u(-0.5, 0.5);
      const Eigen::Vector3d off = Eigen::Vector3d(ox, oy, oz) * length_m;
      const double width = width_m * u(0.7, 1.3), length = length_m * u(0.7, 1.3);
      leaf(c + off, length, width, 0.004, m);
    }
  }

  /// A bushy plant: stems fanning out of a small base, leaves on their upper parts.
  void bush(const Eigen::Vector3d& base, int stems, double height_m, double leaf_m, int leaves_per_stem,
            Material m = Material::Bendable) {
    for (int i = 0; i < stems; ++i) {
      const Eigen::Vector3d b = base + on_ground(-0.05, 0.05, -0.05, 0.05);
      const Eigen::Vector3d dir = tilted(0.1, 0.75);
      const double radius = u(0.003, 0.006), length = height_m * u(0.6, 1.1);
      const Eigen::Vector3d top = stem(b, dir, length, radius, m);
      leaves_along(b, top, leaves_per_stem, leaf_m, 0.6 * leaf_m, m);
    }
  }
};

}  // namespace feeler::sim::detail
