// rotation_between against Eigen's Quaternion::FromTwoVectors (the reference it replaces), bit for bit where the
// directions are not opposite, and against the definition (a rotation taking `from` onto `to`) where they are.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "feeler/core/random.hpp"
#include "feeler/geometry/rotation.hpp"

using feeler::rotation_between;

namespace {

template <class S>
Eigen::Matrix<S, 3, 1> random_direction(feeler::SplitMix64& rng) {
  Eigen::Matrix<S, 3, 1> v;
  do {
    for (int i = 0; i < 3; ++i) v[i] = S(rng.uniform(-1.0, 1.0));
  } while (v.norm() < S(0.1));
  return v * S(rng.uniform(0.2, 5.0));  // not unit: both functions normalise
}

template <class S>
void check_same_as_eigen(const Eigen::Matrix<S, 3, 1>& from, const Eigen::Matrix<S, 3, 1>& to) {
  const Eigen::Quaternion<S> ours = rotation_between(from, to);
  const Eigen::Quaternion<S> eigen = Eigen::Quaternion<S>::FromTwoVectors(from, to);
  CAPTURE(from.transpose());
  CAPTURE(to.transpose());
  CHECK(ours.coeffs() == eigen.coeffs());
  CHECK(ours.toRotationMatrix() == eigen.toRotationMatrix());
}

}  // namespace

TEST_CASE_TEMPLATE("rotation_between is Eigen's FromTwoVectors bit for bit away from opposite directions", S, float,
                   double) {
  feeler::SplitMix64 rng(7);
  for (int i = 0; i < 2000; ++i) check_same_as_eigen<S>(random_direction<S>(rng), random_direction<S>(rng));
  // The simulator's use: the local y axis onto directions tilted 0.05-0.7 rad from straight up (y down).
  for (int i = 0; i < 500; ++i) {
    const double tilt = rng.uniform(0.05, 0.7), heading = rng.uniform(-3.14159, 3.14159);
    const Eigen::Matrix<S, 3, 1> up(S(std::sin(tilt) * std::cos(heading)), S(-std::cos(tilt)),
                                    S(std::sin(tilt) * std::sin(heading)));
    check_same_as_eigen<S>(Eigen::Matrix<S, 3, 1>::UnitY(), up);
  }
  // The agent's use: an estimated ground's up onto straight up, a few degrees apart, and exactly equal.
  check_same_as_eigen<S>(Eigen::Matrix<S, 3, 1>(S(0.01), S(-0.999), S(0.04)), Eigen::Matrix<S, 3, 1>(0, -1, 0));
  check_same_as_eigen<S>(Eigen::Matrix<S, 3, 1>(0, -1, 0), Eigen::Matrix<S, 3, 1>(0, -1, 0));
}

TEST_CASE_TEMPLATE("opposite and nearly opposite directions are turned onto each other", S, float, double) {
  const S tol = S(std::is_same_v<S, float> ? 1e-5 : 1e-12);
  feeler::SplitMix64 rng(11);
  for (int i = 0; i < 400; ++i) {
    const Eigen::Matrix<S, 3, 1> from = random_direction<S>(rng);
    Eigen::Matrix<S, 3, 1> to = -from.normalized();
    // Half of them a little off opposite, inside FromTwoVectors' SVD band (1 + cosine < 1e-5 float, 1e-12 double).
    if (i % 2) to += random_direction<S>(rng).normalized() * S(std::is_same_v<S, float> ? 5e-4 : 5e-7);
    to *= S(rng.uniform(0.5, 2.0));
    const Eigen::Matrix<S, 3, 3> R = rotation_between(from, to).toRotationMatrix();
    CHECK((R * from.normalized() - to.normalized()).norm() < tol);
    CHECK((R.transpose() * R - Eigen::Matrix<S, 3, 3>::Identity()).norm() < tol);
    CHECK(R.determinant() == doctest::Approx(1.0).epsilon(1e-5));
  }
  for (int axis = 0; axis < 3; ++axis) {  // along the coordinate axes, where the least aligned axis is a tie
    const Eigen::Matrix<S, 3, 1> e = Eigen::Matrix<S, 3, 1>::Unit(axis);
    const Eigen::Matrix<S, 3, 3> R = rotation_between<S>(e, -e).toRotationMatrix();
    CHECK((R * e + e).norm() < tol);
    CHECK(R.allFinite());
  }
}
