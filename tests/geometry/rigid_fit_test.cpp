// Rigid fit: exact recovery of random transforms, proper rotations only, degenerate sets refused,
// outlier pairs rejected.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "feeler/geometry/rigid_fit.hpp"
#include "support/draws.hpp"
#include "support/synthetic_scene.hpp"

using feeler::Cloud;
using feeler::RigidFitStatus;
using feeler::RigidFitter;
using feeler::test::Rng;

namespace {

Eigen::Isometry3d random_transform(Rng& rng) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = feeler::test::random_quaternion(rng).toRotationMatrix();
  t.translation() = feeler::test::uniform3(rng, -2, 2);
  return t;
}

Cloud<double> random_points(Rng& rng, std::size_t n) {
  Cloud<double> p;
  for (std::size_t i = 0; i < n; ++i) p.push_back(feeler::test::uniform3(rng, -1, 1));
  return p;
}

template <class S>
Cloud<S> apply(const Eigen::Isometry3d& t, const Cloud<double>& p) {
  Cloud<S> out;
  for (const auto& x : p) out.push_back((t * x).cast<S>());
  return out;
}

template <class S>
Cloud<S> cast(const Cloud<double>& p) {
  return apply<S>(Eigen::Isometry3d::Identity(), p);
}

}  // namespace

TEST_CASE_TEMPLATE("rigid fit recovers random transforms from exact pairs", S, float, double) {
  const double tol = std::is_same_v<S, double> ? 1e-9 : 1e-4;
  Rng rng{1};
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d truth = random_transform(rng);
    const Cloud<double> src = random_points(rng, 5 + trial);
    const auto r = RigidFitter<S>().fit(cast<S>(src), apply<S>(truth, src));
    REQUIRE(r.ok());
    const Eigen::Matrix4d got = r.T_dst_src.matrix().template cast<double>();
    CHECK((got - truth.matrix()).cwiseAbs().maxCoeff() < tol);
    CHECK(std::abs(r.T_dst_src.linear().template cast<double>().determinant() - 1) < tol);
    CHECK(double(r.rms_m) < tol);
    CHECK(r.inliers.size() == src.size());
    CHECK(r.residuals_m.size() == src.size());
  }
}

TEST_CASE("rigid fit never returns a reflection") {
  Rng rng{2};
  const Cloud<double> src = random_points(rng, 20);
  Cloud<double> mirrored = src;
  for (auto& p : mirrored) p.x() = -p.x();
  const auto r = RigidFitter<double>().fit(src, mirrored);
  REQUIRE(r.ok());
  CHECK(r.T_dst_src.linear().determinant() == doctest::Approx(1.0).epsilon(1e-12));
  CHECK((r.T_dst_src.linear().transpose() * r.T_dst_src.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(r.rms_m > 0.1);  // a mirror is no rotation: the residual says so
}

TEST_CASE("rigid fit refuses degenerate pair sets") {
  Rng rng{3};
  const Eigen::Isometry3d truth = random_transform(rng);
  auto fit = [&](const Cloud<double>& src, RigidFitter<double>::Settings s = {}) {
    return RigidFitter<double>(s).fit(src, apply<double>(truth, src));
  };
  SUBCASE("too few") {
    const auto r = fit(random_points(rng, 3));  // min_pairs = 4
    CHECK(r.status == RigidFitStatus::TooFewPairs);
    CHECK(r.T_dst_src.matrix() == Eigen::Matrix4d::Identity());
    // Three points are always coplanar: accepted only when planar sets are.
    CHECK(fit(random_points(rng, 3), {.min_pairs = 3}).status == RigidFitStatus::Planar);
    CHECK(fit(random_points(rng, 3), {.min_pairs = 3, .planar_ratio = 0}).ok());
  }
  SUBCASE("collinear and coincident") {
    Cloud<double> line, same;
    for (int i = 0; i < 10; ++i) {
      line.push_back(Eigen::Vector3d(0.1, 0.2, 0.3) * i + Eigen::Vector3d(1e-6 * rng.normal(), 0, 0));
      same.push_back(Eigen::Vector3d(0.5, 0.5, 0.5));
    }
    CHECK(fit(line).status == RigidFitStatus::Collinear);
    CHECK(fit(same).status == RigidFitStatus::Collinear);
  }
  SUBCASE("planar: refused by default, accepted with planar_ratio = 0") {
    Cloud<double> plane;
    for (int i = 0; i < 10; ++i) plane.push_back(feeler::test::uniform3(rng, {-1, -1, 0}, {1, 1, 0.001}));
    const auto refused = fit(plane);
    CHECK(refused.status == RigidFitStatus::Planar);
    CHECK(refused.spread_m[2] < 0.05 * refused.spread_m[0]);
    const auto accepted = fit(plane, {.planar_ratio = 0});
    REQUIRE(accepted.ok());
    CHECK((accepted.T_dst_src.matrix() - truth.matrix()).cwiseAbs().maxCoeff() < 1e-9);
  }
  SUBCASE("bad input throws") {
    const Cloud<double> a = random_points(rng, 5), b = random_points(rng, 6);
    CHECK_THROWS_AS(RigidFitter<double>().fit(a, b), feeler::InvalidArgument);
    Cloud<double> c = a;
    c[2].y() = std::nan("");
    CHECK_THROWS_AS(RigidFitter<double>().fit(a, c), feeler::InvalidArgument);
    CHECK_THROWS_AS(RigidFitter<double>({.min_pairs = 2}), feeler::InvalidArgument);
  }
}

TEST_CASE("rigid fit with outlier rejection drops bad pairs and refits on the rest") {
  Rng rng{4};
  const Eigen::Isometry3d truth = random_transform(rng);
  const Cloud<double> src = random_points(rng, 30);
  Cloud<double> dst = apply<double>(truth, src);
  for (std::size_t i : {3u, 7u, 19u, 20u, 28u}) dst[i] += Eigen::Vector3d(0.2, -0.1, 0.15) * (1 + rng.uniform());
  // Small noise on the others, so the refit is a real least-squares problem.
  for (auto& p : dst) p += 1e-4 * feeler::test::normal3(rng);

  const auto plain = RigidFitter<double>().fit(src, dst);
  REQUIRE(plain.ok());
  CHECK(plain.rms_m > 0.05);  // the bad pairs pull the plain fit away

  const auto robust = RigidFitter<double>({.reject_outliers = true}).fit(src, dst);
  REQUIRE(robust.ok());
  CHECK(robust.inliers.size() == 25);
  for (std::uint32_t bad : {3u, 7u, 19u, 20u, 28u}) CHECK(robust.residuals_m[bad] > 0.1);
  CHECK((robust.T_dst_src.translation() - truth.translation()).norm() < 2e-4);
  CHECK(robust.rms_m < 3e-4);

  Cloud<double> junk = random_points(rng, 30);
  CHECK(RigidFitter<double>({.reject_outliers = true}).fit(src, junk).status == RigidFitStatus::NoConsensus);
}
