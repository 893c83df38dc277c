// Vectors and rotations of independent seeded draws, one statement per draw. The order in which a call's
// arguments are evaluated is unspecified (gcc goes right to left, clang left to right), so a fixture that
// drew inside one, as in Eigen::Vector3d(g.normal(), g.normal(), g.normal()), differed between compilers.
// z is drawn first, then y, then x (and w last): the order the suite's fixtures were recorded in.
#pragma once

#include <Eigen/Geometry>

#include "feeler/core/random.hpp"

namespace feeler::test {

/// (x, y, z) with x uniform in [lo.x, hi.x), and so on.
inline Eigen::Vector3d uniform3(SplitMix64& g, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const double z = g.uniform(lo.z(), hi.z()), y = g.uniform(lo.y(), hi.y()), x = g.uniform(lo.x(), hi.x());
  return {x, y, z};
}
inline Eigen::Vector3d uniform3(SplitMix64& g, double lo = 0, double hi = 1) {
  return uniform3(g, Eigen::Vector3d::Constant(lo), Eigen::Vector3d::Constant(hi));
}

/// Three standard normal draws.
inline Eigen::Vector3d normal3(SplitMix64& g) {
  const double z = g.normal(), y = g.normal(), x = g.normal();
  return {x, y, z};
}

/// A rotation from four standard normal draws (a uniformly distributed unit quaternion).
inline Eigen::Quaterniond random_quaternion(SplitMix64& g) {
  const double z = g.normal(), y = g.normal(), x = g.normal(), w = g.normal();
  return Eigen::Quaterniond(w, x, y, z).normalized();
}

}  // namespace feeler::test
