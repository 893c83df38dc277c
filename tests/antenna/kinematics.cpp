// Inverse and forward kinematics round trips over the workspace, and every limit reported.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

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

TEST_CASE("approximate_atan2 stays within kAngleBound of atan2 in every octant, the sign of a zero kept") {
  double worst = 0;
  for (int i = 0; i <= 400000; ++i) {  // every 16 microradians around the circle, at three scales
    const double angle = -std::numbers::pi + 2 * std::numbers::pi * i / 400000;
    for (double r : {1e-90, 0.7, 3e40}) {
      const double y = r * std::sin(angle), x = r * std::cos(angle);
      worst = std::max(worst, std::abs(AntennaKinematics::approximate_atan2(y, x) - std::atan2(y, x)));
    }
  }
  CHECK(worst < AntennaKinematics::kAngleBound / 10);  // the bound keeps a margin over the fit's error
  for (double y : {0.0, -0.0})
    for (double x : {0.0, -0.0, 1.0, -1.0}) {
      CAPTURE(y);
      CAPTURE(x);
      const double a = AntennaKinematics::approximate_atan2(y, x), want = std::atan2(y, x);
      CHECK(a == want);  // exact on the axes, +-0 and +-pi as atan2 gives them
      CHECK(std::signbit(a) == std::signbit(want));
    }
}

TEST_CASE("reach(p) is inverse(p).reach: random points, the limits' own directions and a hair either side") {
  const double pi = std::numbers::pi;
  const AntennaKinematics::Settings settings[] = {
      {},  // the paper's: +-90 degrees
      {.pan_min_rad = -0.5, .pan_max_rad = 0.3, .tilt_min_rad = -0.2, .tilt_max_rad = 0.6},     // narrow
      {.pan_min_rad = -pi, .pan_max_rad = pi, .extension_min_m = 0.0, .extension_max_m = 2.0},  // all round
      {.pan_min_rad = 2.5, .pan_max_rad = pi, .tilt_min_rad = -pi / 2, .tilt_max_rad = -1.0},   // behind, low
      {.tilt_min_rad = -0.5, .tilt_max_rad = 0.5, .extension_max_m = 1e300},  // squares overflow: too far
      // Limits where the polynomial's argument is near 1, its largest error; down to the joint.
      {.pan_min_rad = -3 * pi / 4,
       .pan_max_rad = pi / 4,
       .tilt_min_rad = -pi / 4,
       .tilt_max_rad = pi / 4,
       .extension_min_m = 0.0},
  };
  std::mt19937_64 g(21);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  for (const auto& s : settings) {
    const AntennaKinematics kin(s);
    std::size_t checked = 0, reachable = 0, near_limit = 0;
    const auto near = [](double angle, double limit) {
      return std::abs(angle - limit) < AntennaKinematics::kAngleBound;
    };
    const auto check = [&](const Eigen::Vector3d& p) {
      const IkResult ik = kin.inverse(p);
      CAPTURE(p.transpose());
      REQUIRE(kin.reach(p) == ik.reach);
      ++checked, reachable += ik.ok();
      // In range, and an angle within the bound of a limit: the answers reach() must leave to inverse().
      if (ik.reach == Reach::Ok || ik.reach == Reach::PanLimit || ik.reach == Reach::TiltLimit)
        near_limit += near(ik.target.pan_rad, s.pan_min_rad) || near(ik.target.pan_rad, s.pan_max_rad) ||
                      near(ik.target.tilt_rad, s.tilt_min_rad) || near(ik.target.tilt_rad, s.tilt_max_rad);
    };
    for (int i = 0; i < 100000; ++i) check({u(g), u(g), u(g)});
    for (int i = 0; i < 20000; ++i) {  // float points, as the planner gives them
      const Eigen::Vector3f p(static_cast<float>(u(g)), static_cast<float>(u(g)), static_cast<float>(u(g)));
      CAPTURE(p.transpose());
      REQUIRE(kin.reach(p) == kin.inverse(p).reach);
    }
    // The limits' directions (and 0), at a hair's breadth either side (inside kAngleBound and beyond it), at
    // ranges inside and at the extension's limits.
    for (double pan : {s.pan_min_rad, s.pan_max_rad, 0.0})
      for (double tilt : {s.tilt_min_rad, s.tilt_max_rad, 0.0})
        for (double hair : {0.0, 1e-13, -1e-13, 1e-12, -1e-12, 2e-12, -2e-12, 1e-9, -1e-9, 9e-6, -9e-6, 2e-5, -2e-5})
          for (bool on_pan : {false, true})
            // 1e-160 m: under kSmallestApproximatedRange, where the squares would lose digits (inverse decides).
            for (double e : {0.3, s.extension_min_m, s.extension_max_m, 0.999, 1e-160, 1e-99})
              check(AntennaKinematics::forward({on_pan ? pan + hair : pan, on_pan ? tilt : tilt + hair, e}));
    // The axes, signed zeros, the poles, tiny and huge coordinates, non-finite ones.
    for (double a : {0.0, -0.0, 1e-300, -1e-300, 1e-120, 0.5, -0.5, 1e120, -1e200, 1e300})
      for (double b : {0.0, -0.0, 0.4, -0.4})
        for (double c : {0.0, -0.0, 0.3, -0.3, 1e-200}) check({a, b, c}), check({b, a, c}), check({c, b, a});
    check({NAN, 0, 0.5});
    check({0, INFINITY, 0.5});
    // Coverage, not behaviour: both answers occur, and points within the bound of a limit are among those checked.
    CAPTURE(checked);
    CHECK(reachable > 400);
    CHECK(reachable < checked);
    CHECK(near_limit > 100);
  }
}
