// Building blocks the object generators share: stems, leaves, bushes (paper III objects).
// In an object's local frame: x right, y down, z away from the robot, origin at the base centre.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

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
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), dir).toRotationMatrix();
}

inline Eigen::Matrix3d yaw(double rad) { return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

struct Builder {
  Rng rng;
  std::vector<Body> bodies;

  double u(double lo, double hi) { return rng.uniform(lo, hi); }
  double angle() { return rng.uniform(-std::numbers::pi, std::numbers::pi); }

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
    const Eigen::Matrix3d R = yaw(angle()) *
                              Eigen::AngleAxisd(u(-1.4, 1.4), Eigen::Vector3d::UnitX()).toRotationMatrix() *
                              Eigen::AngleAxisd(u(-0.6, 0.6), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    bodies.push_back({Ellipsoid{center, R, {0.5 * length_m, 0.5 * thickness_m, 0.5 * width_m}}, m});
  }

  /// `count` leaves spread along the upper part of the segment base -> top.
  void leaves_along(const Eigen::Vector3d& base, const Eigen::Vector3d& top, int count, double length_m, double width_m,
                    Material m = Material::Bendable) {
    for (int i = 0; i < count; ++i) {
      const Eigen::Vector3d c = base + (top - base) * u(0.4, 1.0);
      const Eigen::Vector3d off(u(-0.5, 0.5) * length_m, u(-0.2, 0.2) * length_m, u(-0.5, 0.5) * length_m);
      leaf(c + off, length_m * u(0.7, 1.3), width_m * u(0.7, 1.3), 0.004, m);
    }
  }

  /// A bushy plant: stems fanning out of a small base, leaves on their upper parts.
  void bush(const Eigen::Vector3d& base, int stems, double height_m, double leaf_m, int leaves_per_stem,
            Material m = Material::Bendable) {
    for (int i = 0; i < stems; ++i) {
      const Eigen::Vector3d b = base + at(u(-0.05, 0.05), 0, u(-0.05, 0.05));
      const Eigen::Vector3d dir = upward(u(0.1, 0.75), angle());
      const Eigen::Vector3d top = stem(b, dir, height_m * u(0.6, 1.1), u(0.003, 0.006), m);
      leaves_along(b, top, leaves_per_stem, leaf_m, 0.6 * leaf_m, m);
    }
  }
};

}  // namespace feeler::sim::detail
