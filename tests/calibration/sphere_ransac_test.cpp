// RANSAC and the sphere model: recovery under Kinect noise and outliers, determinism, refusal,
// the stopping rule, and the refit's constraint re-check.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "calibration/synthetic_scene.hpp"
#include "feeler/calibration/ransac.hpp"
#include "feeler/calibration/sphere_model.hpp"
#include "support/draws.hpp"

using feeler::Cloud;
using feeler::Point3;
using feeler::Ransac;
using feeler::RansacStatus;
using feeler::Refinement;
using feeler::SphereModel;
using feeler::test::Rng;

namespace {

/// The camera-facing half of a sphere seen from the origin, noisy along the viewing ray with
/// the Kinect model, then `outliers` points uniform in a 30 cm cube around it; shuffled.
template <class S>
Cloud<S> noisy_sphere(const Eigen::Vector3d& c, double r, std::size_t surface, std::size_t outliers, Rng& rng) {
  Cloud<S> out;
  while (out.size() < surface) {
    const Eigen::Vector3d n = feeler::test::unit_vector(rng);
    const Eigen::Vector3d p = c + r * n;
    if (n.dot(p) >= 0) continue;  // faces away from the camera
    const double z = p.z();
    out.push_back((p * (1 + feeler::test::kinect_sigma_m(z) * rng.normal() / z)).cast<S>());
  }
  for (std::size_t i = 0; i < outliers; ++i)
    out.push_back((c + feeler::test::uniform3(rng, -0.15, 0.15)).template cast<S>());
  for (std::size_t i = out.size(); i > 1; --i) std::swap(out[i - 1], out[rng.next() % i]);
  return out;
}

const Eigen::Vector3d kCenter(0.05, -0.04, 0.85);

}  // namespace

TEST_CASE_TEMPLATE("sphere RANSAC recovers a 3 cm sphere from Kinect noise with 50% outliers", S, float, double) {
  for (std::uint64_t trial = 0; trial < 5; ++trial) {
    Rng rng{100 + trial};
    const Cloud<S> cloud = noisy_sphere<S>(kCenter, 0.03, 500, 500, rng);
    const auto r = feeler::find_sphere(cloud, typename SphereModel<S>::Settings{}, Ransac{}, trial);
    REQUIRE(r.found());
    CHECK(r.refinement == Refinement::Accepted);
    CHECK((r.model->center.template cast<double>() - kCenter).norm() < 1e-3);
    CHECK(std::abs(double(r.model->radius_m) - 0.03) < 1e-3);
    // Most surface points are inliers, few outliers are (the 5 mm shell holds ~2% of the cube).
    CHECK(r.inliers.size() > 450);
    CHECK(r.inliers.size() < 530);
  }
}

TEST_CASE("sphere RANSAC with a known radius estimates the centre only") {
  Rng rng{3};
  const Cloud<float> cloud = noisy_sphere<float>(kCenter, 0.03, 400, 400, rng);
  const auto r =
      feeler::find_sphere(cloud, {.radius_min_m = 0.02f, .radius_max_m = 0.04f, .known_radius_m = 0.03f}, Ransac{}, 1);
  REQUIRE(r.found());
  CHECK(r.model->radius_m == 0.03f);
  CHECK((r.model->center.cast<double>() - kCenter).norm() < 1e-3);
}

TEST_CASE("sphere RANSAC: same seed, same result; another seed, a close one") {
  Rng rng{11};
  const Cloud<float> cloud = noisy_sphere<float>(kCenter, 0.03, 300, 300, rng);
  const auto a = feeler::find_sphere(cloud, {}, Ransac{}, 42);
  const auto b = feeler::find_sphere(cloud, {}, Ransac{}, 42);
  const auto c = feeler::find_sphere(cloud, {}, Ransac{}, 43);
  REQUIRE(a.found());
  REQUIRE(c.found());
  CHECK(a.model->center == b.model->center);
  CHECK(a.model->radius_m == b.model->radius_m);
  CHECK(a.inliers == b.inliers);
  CHECK(a.iterations == b.iterations);
  CHECK((a.model->center - c.model->center).norm() < 1e-3f);
}

TEST_CASE("sphere RANSAC refuses when there is no sphere") {
  Rng rng{5};
  SUBCASE("uniform clutter, tip-sized radius limits") {
    // (With radii up to 25 cm a sphere inside the cube would hold ~10% of the clutter by chance.)
    Cloud<float> clutter;
    for (int i = 0; i < 1000; ++i)
      clutter.push_back(feeler::test::uniform3(rng, {-0.15, -0.15, 0.7}, {0.15, 0.15, 1.0}).cast<float>());
    const auto r = feeler::find_sphere(clutter, {.radius_min_m = 0.005f, .radius_max_m = 0.05f}, Ransac{}, 1);
    CHECK(r.status == RansacStatus::NoConsensus);
    CHECK_FALSE(r.model.has_value());
    CHECK(r.inliers.empty());
  }
  SUBCASE("a noisy plane, tip-sized radius limits") {
    Cloud<float> plane;
    for (int i = 0; i < 1000; ++i) {
      const double z = 1.0 + 0.0017 * rng.normal(), y = rng.uniform(-0.3, 0.3), x = rng.uniform(-0.3, 0.3);
      plane.push_back(Point3<float>(float(x), float(y), float(z)));
    }
    const auto r = feeler::find_sphere(plane, {.radius_min_m = 0.005f, .radius_max_m = 0.1f}, Ransac{}, 1);
    CHECK(r.status == RansacStatus::NoConsensus);
  }
  SUBCASE("too few points") {
    const Cloud<float> three = {Point3<float>(0, 0, 1), Point3<float>(0.01f, 0, 1), Point3<float>(0, 0.01f, 1)};
    CHECK(feeler::find_sphere(three, {}, Ransac{}, 1).status == RansacStatus::TooFewPoints);
  }
}

TEST_CASE("a refit that leaves the radius limits is rejected and the sampled sphere kept") {
  // True radius 31 mm, limit 30.2 mm: noisy 4-point hypotheses fall inside, the refit does not.
  Rng rng{21};
  const Cloud<float> cloud = noisy_sphere<float>(kCenter, 0.031, 400, 0, rng);
  const auto r = feeler::find_sphere(cloud, {.radius_min_m = 0.02f, .radius_max_m = 0.0302f}, Ransac{}, 1);
  REQUIRE(r.found());
  CHECK(r.refinement == Refinement::RejectedLimits);
  CHECK(r.model->radius_m <= 0.0302f);
  CHECK(r.inliers.size() == r.sampled_inliers);
}

namespace {
/// 1-D "constant" model for testing the estimator alone: sample one value, inliers near it.
struct ConstantModel {
  using Params = double;
  static constexpr std::size_t sample_size = 1;
  const std::vector<double>& x;
  std::size_t size() const { return x.size(); }
  std::optional<double> fit(std::span<const std::uint32_t> s) const { return x[s[0]]; }
  double distance(double v, std::size_t i) const { return std::abs(x[i] - v); }
  std::optional<double> refine(double, std::span<const std::uint32_t> in) const {
    double sum = 0;
    for (auto i : in) sum += x[i];
    return sum / double(in.size());
  }
};
static_assert(feeler::RansacModel<ConstantModel>);
}  // namespace

TEST_CASE("RANSAC stopping rule: log(1 - confidence) / log(1 - w^s)") {
  std::vector<double> x;
  SUBCASE("all inliers: one hypothesis suffices") {
    x.assign(100, 1.0);
    const auto r = Ransac({.inlier_threshold = 0.1}).run(ConstantModel{x}, 1);
    REQUIRE(r.found());
    CHECK(r.iterations == 1);
    CHECK(*r.model == 1.0);
  }
  SUBCASE("half inliers, s = 1, confidence 0.99: at least 7 draws, stopping soon after the first inlier") {
    for (int i = 0; i < 50; ++i) x.push_back(5.0);
    for (int i = 0; i < 50; ++i) x.push_back(100.0 + 10 * i);  // outliers, pairwise far apart
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      const auto r = Ransac({.inlier_threshold = 0.1, .confidence = 0.99}).run(ConstantModel{x}, seed);
      REQUIRE(r.found());
      CHECK(r.inliers.size() == 50);
      CHECK(r.iterations >= 7);   // ceil(log(0.01) / log(0.5)) = 7
      CHECK(r.iterations <= 30);  // a first inlier draw after 30 has probability 2^-30
    }
  }
  SUBCASE("no consensus: the iteration cap holds") {
    for (int i = 0; i < 100; ++i) x.push_back(10.0 * i);
    const auto r = Ransac({.inlier_threshold = 0.1, .max_iterations = 37, .min_inliers = 2}).run(ConstantModel{x}, 1);
    CHECK(r.status == RansacStatus::NoConsensus);
    CHECK(r.iterations == 37);
  }
}

TEST_CASE("RANSAC and sphere settings are validated") {
  CHECK_THROWS_AS(Ransac({.inlier_threshold = 0}), feeler::InvalidArgument);
  CHECK_THROWS_AS(Ransac({.confidence = 1.0}), feeler::InvalidArgument);
  CHECK_THROWS_AS(Ransac({.max_iterations = 0}), feeler::InvalidArgument);
  CHECK_THROWS_AS(Ransac({.min_inlier_ratio = 1.5}), feeler::InvalidArgument);
  const Cloud<float> none;
  CHECK_THROWS_AS(SphereModel<float>(none, {.radius_min_m = 0.1f, .radius_max_m = 0.05f}), feeler::InvalidArgument);
  CHECK_THROWS_AS(SphereModel<float>(none, {.radius_min_m = 0.01f, .radius_max_m = 0.05f, .known_radius_m = 0.2f}),
                  feeler::InvalidArgument);
}
