// RANSAC and the sphere model: recovery under Kinect noise and outliers, determinism, refusal,
// the stopping rule, and the refit's constraint re-check; the square-root-free inlier scans
// against distance() point for point, any PointCloud (strided, non-contiguous) against the packed
// cloud, and the tip benchmark's accuracy over 50 seeds.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "../../bench/tip_cloud.hpp"  // the benchmarks' tip fixture: the accuracy they report is checked here
#include "feeler/cloud/strided_view.hpp"
#include "feeler/geometry/ransac.hpp"
#include "feeler/geometry/sphere_model.hpp"
#include "support/draws.hpp"
#include "support/synthetic_scene.hpp"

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
  CHECK_THROWS_AS(Ransac({.confidence = 0.0}), feeler::InvalidArgument);
  CHECK_THROWS_AS(Ransac({.confidence = 1.5}), feeler::InvalidArgument);
  CHECK_NOTHROW(Ransac({.confidence = 1.0}));  // a fixed budget
  CHECK_THROWS_AS(Ransac({.max_iterations = 0}), feeler::InvalidArgument);
  CHECK_THROWS_AS(Ransac({.min_inlier_ratio = 1.5}), feeler::InvalidArgument);
  const Cloud<float> none;
  CHECK_THROWS_AS(SphereModel<float>(none, {.radius_min_m = 0.1f, .radius_max_m = 0.05f}), feeler::InvalidArgument);
  CHECK_THROWS_AS(SphereModel<float>(none, {.radius_min_m = 0.01f, .radius_max_m = 0.05f, .known_radius_m = 0.2f}),
                  feeler::InvalidArgument);
}

TEST_CASE("RANSAC confidence 1 draws the whole budget") {
  std::vector<double> x(100, 1.0);
  const auto r = Ransac({.inlier_threshold = 0.1, .confidence = 1, .max_iterations = 57}).run(ConstantModel{x}, 1);
  REQUIRE(r.found());
  CHECK(r.iterations == 57);
}

// ---- the inlier scans: exactly distance() <= threshold ----------------------------------------
//
// What is exact: SphereModel::count_inliers and collect_inliers give, for every point, the verdict
// of distance(sphere, i) <= threshold, bit for bit, for finite coordinates of ordinary magnitude
// (no product under float's normal range). The squared test decides a point only when it is
// clear of a band edge by 64 epsilons of r + t (1024 on the viewpoint's half-space test); a point
// nearer an edge goes to distance() itself. The checks below put points on the edges (within a few
// ulps) and confirm that some of them do take that way.

namespace {

template <class S>
std::size_t brute_count(const SphereModel<S>& m, const feeler::Sphere<S>& sphere, double t) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < m.size(); ++i) n += m.distance(sphere, i) <= t;
  return n;
}

template <class S>
std::vector<std::uint32_t> brute_inliers(const SphereModel<S>& m, const feeler::Sphere<S>& sphere, double t) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (m.distance(sphere, i) <= t) out.push_back(static_cast<std::uint32_t>(i));
  return out;
}

/// Points at |p - c| = r - t and r + t (and a few ulps either side), points on the viewpoint's
/// cone |(p - c).(v - p)| = 0.2 |p - c| |v - p| found by bisection, and random points in and around
/// the band; a NaN and an infinite point.
template <class S>
Cloud<S> edge_cloud(const Point3<S>& c, S r, double t, const Point3<S>& view, Rng& rng) {
  Cloud<S> out;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d u = feeler::test::unit_vector(rng);
    for (const double len : {double(r) - t, double(r) + t}) {
      if (len < 0) continue;
      Point3<S> p = (c.template cast<double>() + len * u).template cast<S>();
      for (int step = 0; step < 3; ++step) {  // nudge along x by ulps: both sides of the edge
        out.push_back(p);
        p.x() = std::nextafter(p.x(), std::numeric_limits<S>::infinity());
      }
    }
  }
  // The half-space edge on the sphere's surface: bisect the angle between a visible and a hidden point.
  const Eigen::Vector3d cd = c.template cast<double>(), vd = view.template cast<double>();
  const Eigen::Vector3d w = (vd - cd).normalized();
  auto hidden = [&](const Eigen::Vector3d& p) {
    return (p - cd).dot(vd - p) < -0.2 * (p - cd).norm() * (vd - p).norm();
  };
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d side = feeler::test::unit_vector(rng);
    const Eigen::Vector3d across = (side - w * w.dot(side)).normalized();
    const double radius = double(r) + t * rng.uniform(-0.9, 0.9);
    auto at = [&](double a) { return Eigen::Vector3d(cd + radius * (std::cos(a) * w + std::sin(a) * across)); };
    double lo = 0, hi = std::numbers::pi;  // at(0) faces the viewpoint, at(pi) faces away
    if (hidden(at(lo)) || !hidden(at(hi))) continue;
    for (int it = 0; it < 60; ++it) (hidden(at(0.5 * (lo + hi))) ? hi : lo) = 0.5 * (lo + hi);
    out.push_back(at(lo).template cast<S>());
    out.push_back(at(hi).template cast<S>());
  }
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d u = feeler::test::unit_vector(rng);
    out.push_back((c.template cast<double>() + rng.uniform(0, 2 * (double(r) + t)) * u).template cast<S>());
  }
  out.push_back(Point3<S>::Constant(std::numeric_limits<S>::quiet_NaN()));
  out.push_back(Point3<S>(std::numeric_limits<S>::infinity(), 0, 0));
  return out;
}

}  // namespace

TEST_CASE_TEMPLATE("the sphere's inlier scans decide every point as distance() <= threshold does", S, float, double) {
  Rng rng{77};
  std::size_t unsure = 0, edge_points = 0;
  for (int trial = 0; trial < 40; ++trial) {
    CAPTURE(trial);
    const Point3<S> c = feeler::test::uniform3(rng, {-0.5, -0.5, 0.3}, {0.5, 0.5, 2.0}).cast<S>();
    const S r = S(rng.uniform(0.005, 0.25));
    // The threshold: feeler's 5 mm, a hair-thin band, and one wider than the radius (no lower edge).
    const double t = trial % 3 == 0 ? 0.005 : trial % 3 == 1 ? 1e-4 : 1.5 * double(r);
    const Point3<S> view =
        trial % 2 ? Point3<S>(Point3<S>::Zero()) : Point3<S>(c + Point3<S>(S(0.1), S(-0.2), S(-0.5)));
    const Cloud<S> cloud = edge_cloud<S>(c, r, t, view, rng);
    for (const bool with_view : {false, true}) {
      CAPTURE(with_view);
      typename SphereModel<S>::Settings settings;
      if (with_view) settings.viewpoint = view;
      const SphereModel<S> model(cloud, settings);
      const feeler::Sphere<S> sphere{c, r};
      const std::size_t truth = brute_count(model, sphere, t);
      CHECK(model.count_inliers(sphere, t, 0) == truth);
      std::vector<std::uint32_t> collected;
      model.collect_inliers(sphere, t, collected);
      CHECK(collected == brute_inliers(model, sphere, t));
      // The early exit: the exact count whenever it beats to_beat, else a bound at most to_beat.
      for (const std::size_t to_beat : {std::size_t{0}, truth / 2, truth ? truth - 1 : 0, truth, truth + 7}) {
        const std::size_t got = model.count_inliers(sphere, t, to_beat);
        if (truth > to_beat) {
          CHECK(got == truth);
        } else {
          CHECK(got <= to_beat);
        }
      }
      const auto band = feeler::detail::make_band(c, r, t, settings.viewpoint);
      for (const auto& p : cloud) unsure += feeler::detail::classify(band, p) == feeler::detail::BandVerdict::Unsure;
      edge_points += cloud.size();
    }
  }
  MESSAGE("points left to distance(): " << unsure << " of " << edge_points);
  CHECK(unsure > 0);  // the edge points do take the exact way
}

TEST_CASE("sphere RANSAC reads a StridedView and a non-contiguous cloud as the packed cloud") {
  Rng rng{31};
  const Cloud<float> packed = noisy_sphere<float>(kCenter, 0.03, 500, 400, rng);
  // x, y, z inside 20-byte records (an intensity and a ring number after them), as a sensor buffer.
  std::vector<float> records;
  for (const auto& p : packed) records.insert(records.end(), {p.x(), p.y(), p.z(), 7.0f, -1.0f});
  const feeler::StridedView<float> strided(records.data(), packed.size(), 5 * sizeof(float));
  // Row-major 3 x n: a PointCloud with no fixed-stride xyz, read point by point.
  Eigen::Matrix<float, 3, Eigen::Dynamic, Eigen::RowMajor> rows(3, Eigen::Index(packed.size()));
  for (std::size_t i = 0; i < packed.size(); ++i) rows.col(Eigen::Index(i)) = packed[i];
  static_assert(!feeler::ContiguousCloud<decltype(rows)>);

  for (const auto& settings :
       {SphereModel<float>::Settings{},
        SphereModel<float>::Settings{.viewpoint = Point3<float>::Zero(), .sample_radius_m = 0.06f}}) {
    for (const double confidence : {0.99, 1.0}) {
      const Ransac ransac({.confidence = confidence});
      const auto a = feeler::find_sphere(packed, settings, ransac, 9);
      const auto b = feeler::find_sphere(strided, settings, ransac, 9);
      const auto c = feeler::find_sphere(rows, settings, ransac, 9);
      REQUIRE(a.found());
      for (const auto* other : {&b, &c}) {
        REQUIRE(other->found());
        CHECK(other->model->center == a.model->center);
        CHECK(other->model->radius_m == a.model->radius_m);
        CHECK(other->inliers == a.inliers);
        CHECK(other->iterations == a.iterations);
        CHECK(other->sampled_inliers == a.sampled_inliers);
      }
    }
  }
}

TEST_CASE("the tip benchmark's cloud: worst centre error over 50 seeds under 1 mm") {
  // bench/tip_cloud.hpp: 700 Kinect-noisy points of a 2 cm tip's visible cap and 300 in a 20 cm
  // cube; the settings bench_calibration_pcl gives feeler and PCL. Accuracy only, no timing.
  const SphereModel<float>::Settings sphere{.radius_min_m = 0.005f, .radius_max_m = 0.25f};
  for (const double confidence : {0.99, 1.0}) {
    CAPTURE(confidence);
    const Ransac ransac({.inlier_threshold = 0.005, .confidence = confidence, .max_iterations = 1000});
    double worst_m = 0, sum_m = 0;
    for (std::uint64_t seed = 1; seed <= 50; ++seed) {
      const auto r = feeler::find_sphere(feeler::bench::tip_cloud(seed), sphere, ransac, seed);
      REQUIRE(r.found());
      const double error_m = (r.model->center.cast<double>() - feeler::bench::kTip).norm();
      worst_m = std::max(worst_m, error_m);
      sum_m += error_m;
    }
    MESSAGE("centre error over 50 seeds: worst " << 1e3 * worst_m << " mm, mean " << 1e3 * sum_m / 50 << " mm");
    CHECK(worst_m <= 0.001);
  }
}
