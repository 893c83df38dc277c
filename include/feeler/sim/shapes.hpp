// Simulator primitives (box, cylinder, ellipsoid, plane) with bounds and transforms.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <variant>

#include <Eigen/Geometry>

namespace feeler::sim {

/// Oriented box: `rotation` maps box axes to the parent frame.
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Constant(0.5);
};

/// Finite solid cylinder with flat caps; `axis` is a unit vector.
struct Cylinder {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  double radius_m = 0.05;
  double half_length_m = 0.5;
};

/// Ellipsoid: `rotation` maps its principal axes (radii x, y, z) to the parent frame.
struct Ellipsoid {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d radii_m = Eigen::Vector3d::Constant(0.1);
};

/// Infinite plane through `point` with unit `normal` (the ground; a plane has no bounds).
struct Plane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitY();
};

using Shape = std::variant<Box, Cylinder, Ellipsoid, Plane>;

/// Axis-aligned bounds; `bounded == false` for a plane.
struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool bounded = true;

  void extend(const Aabb& o) {
    min = min.cwiseMin(o.min);
    max = max.cwiseMax(o.max);
    bounded = bounded && o.bounded;
  }
  bool overlaps(const Aabb& o) const {
    if (!bounded || !o.bounded) return true;
    return (min.array() <= o.max.array()).all() && (o.min.array() <= max.array()).all();
  }
};

/// Finite, with positive sizes, unit axes and normals, orthonormal rotations: what the intersection
/// code assumes.
inline bool is_valid(const Shape& shape) {
  constexpr double tol = 1e-6;
  auto unit = [&](const Eigen::Vector3d& v) { return v.allFinite() && std::abs(v.norm() - 1.0) < tol; };
  auto rotation = [&](const Eigen::Matrix3d& R) {
    return R.allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < tol;
  };
  auto positive = [](const Eigen::Vector3d& v) { return v.allFinite() && (v.array() > 0).all(); };
  return std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Plane>) {
          return s.point.allFinite() && unit(s.normal);
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          return s.center.allFinite() && unit(s.axis) && s.radius_m > 0 && s.half_length_m > 0 &&
                 std::isfinite(s.radius_m) && std::isfinite(s.half_length_m);
        } else if constexpr (std::is_same_v<T, Box>) {
          return s.center.allFinite() && rotation(s.rotation) && positive(s.half_extents_m);
        } else {
          return s.center.allFinite() && rotation(s.rotation) && positive(s.radii_m);
        }
      },
      shape);
}

/// Tight axis-aligned bounds of a shape.
inline Aabb bounds(const Shape& shape) {
  return std::visit(
      [](const auto& s) -> Aabb {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Plane>) {
          const double inf = std::numeric_limits<double>::infinity();
          return {Eigen::Vector3d::Constant(-inf), Eigen::Vector3d::Constant(inf), false};
        } else {
          Eigen::Vector3d e;
          if constexpr (std::is_same_v<T, Box>) {
            e = s.rotation.cwiseAbs() * s.half_extents_m;
          } else if constexpr (std::is_same_v<T, Cylinder>) {
            // The axis contributes h |a_i| along axis i, the cap discs r sqrt(1 - a_i^2).
            e = s.axis.cwiseAbs() * s.half_length_m +
                ((1.0 - s.axis.array().square()).max(0.0).sqrt() * s.radius_m).matrix();
          } else {
            e = (s.rotation * s.radii_m.asDiagonal()).rowwise().norm();
          }
          return {s.center - e, s.center + e, true};
        }
      },
      shape);
}

/// The shape moved by a rigid transform.
inline Shape transformed(const Shape& shape, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return std::visit(
      [&](auto s) -> Shape {
        using T_ = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T_, Plane>) {
          s.point = T * s.point;
          s.normal = R * s.normal;
        } else if constexpr (std::is_same_v<T_, Cylinder>) {
          s.center = T * s.center;
          s.axis = R * s.axis;
        } else {
          s.center = T * s.center;
          s.rotation = R * s.rotation;
        }
        return s;
      },
      shape);
}

}  // namespace feeler::sim
