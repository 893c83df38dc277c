// Inverse and forward kinematics round trips over the workspace, and every limit reported.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "feeler/antenna/kinematics.hpp"

using namespace feeler;

TEST_CASE("IK(FK(q)) = q over the joint space, FK(IK(p)) = p over the workspace") {
  const AntennaKinematics kin;
  const double pi = std::numbers::pi;
  int checked = 0;
  for (int a = 0; a <= 12; ++a)
    for (int b = 1; b < 12; ++b)  // tilt strictly inside (-90, 90) degrees: pan is free at the poles
      for (int e = 0; e <= 4; ++e) {
        // Extension strictly inside [0.05, 1]: IK compares the range without tolerance, so FK
        // round-off at the limit itself may read as out of reach.
        const JointTarget q{-pi / 2 + pi * a / 12, -pi / 2 + pi * b / 12, 0.06 + 0.93 * e / 4};
        const Eigen::Vector3d p = AntennaKinematics::forward(q);
        const IkResult ik = kin.inverse(p);
        CAPTURE(q.pan_rad);
        CAPTURE(q.tilt_rad);
        CAPTURE(q.extension_m);
        REQUIRE(ik.ok());
        CHECK(ik.target.pan_rad == doctest::Approx(q.pan_rad));
        CHECK(ik.target.tilt_rad == doctest::Approx(q.tilt_rad));
        CHECK(ik.target.extension_m == doctest::Approx(q.extension_m));
        CHECK((AntennaKinematics::forward(ik.target) - p).norm() < 1e-12);
        CHECK(kin.within_limits(ik.target));
        ++checked;
      }
  CHECK(checked == 13 * 11 * 5);
}

TEST_CASE("hand-checked directions: forward, right, up") {
  const AntennaKinematics kin;
  const IkResult right = kin.inverse(Eigen::Vector3d(0.5, 0, 0.5));  // 45 degrees to the right
  CHECK(right.target.pan_rad == doctest::Approx(std::numbers::pi / 4));
  CHECK(right.target.tilt_rad == doctest::Approx(0));
  CHECK(right.target.extension_m == doctest::Approx(std::sqrt(0.5)));
  const IkResult up = kin.inverse(Eigen::Vector3d(0, -0.3, 0.3));  // y down: -y is up
  CHECK(up.target.tilt_rad == doctest::Approx(std::numbers::pi / 4));
  const IkResult pole = kin.inverse(Eigen::Vector3d(0, -0.5, 0));  // straight up: pan 0
  CHECK(pole.ok());
  CHECK(pole.target.pan_rad == 0);
}

TEST_CASE("targets outside the limits are reported, never clamped") {
  const AntennaKinematics kin;
  CHECK(kin.inverse(Eigen::Vector3d(0, 0, 1.2)).reach == Reach::TooFar);
  CHECK(kin.inverse(Eigen::Vector3d(0, 0, 0.01)).reach == Reach::TooClose);
  CHECK(kin.inverse(Eigen::Vector3d(0.1, 0, -0.5)).reach == Reach::PanLimit);  // behind
  CHECK(kin.inverse(Eigen::Vector3d(NAN, 0, 0.5)).reach == Reach::NonFinite);
  const AntennaKinematics narrow({.tilt_min_rad = -0.2, .tilt_max_rad = 0.2});
  CHECK(narrow.inverse(Eigen::Vector3d(0, -0.5, 0.5)).reach == Reach::TiltLimit);
  CHECK(narrow.inverse(Eigen::Vector3d(0, 0.05, 0.5)).ok());
  CHECK_FALSE(kin.within_limits({0, 0, 1.5}));
  CHECK_FALSE(kin.within_limits({2.0, 0, 0.5}));
  CHECK_FALSE(kin.within_limits({0, NAN, 0.5}));
  CHECK(kin.within_limits({std::numbers::pi / 2, -std::numbers::pi / 2, 1.0}));  // the limits themselves
  CHECK_THROWS_AS(AntennaKinematics({.extension_min_m = 2.0}), InvalidArgument);
}
