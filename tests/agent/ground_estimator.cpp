// The per-frame ground: a tilted plane recovered from noisy points with clutter above it, the prior kept
// when there is no ground, walls refused; in simulation, slopes of 5-15 degrees and a camera pitched 10.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "feeler/agent/ground_estimator.hpp"
#include "feeler/core/random.hpp"
#include "feeler/sim.hpp"
#include "support/sim_fixtures.hpp"

using namespace feeler;
using feeler::test::kDeg;
using feeler::test::small_camera;

namespace {

// The ground under a level camera 0.3 m up, tilted by `slope` about x (rising ahead): up = (0, -cos, -sin).
GroundPlane<double> sloped(double slope) { return {{0, -std::cos(slope), -std::sin(slope)}, 0.3 * std::cos(slope)}; }

// Points of `g` over 0.5-3 m ahead with 5 mm noise, plus a cloud of clutter up to 0.5 m above it.
Cloud<float> ground_frame(const GroundPlane<double>& g, std::uint64_t seed, int ground_points, int clutter) {
  SplitMix64 rng(seed);
  Cloud<float> out;
  const Eigen::Vector3d up = g.up.normalized();
  const Eigen::Vector3d along = up.cross(Eigen::Vector3d::UnitX()).normalized();  // forward along the plane
  const Eigen::Vector3d origin = -g.offset_m * up;                                // foot of the camera
  for (int i = 0; i < ground_points + clutter; ++i) {
    const double f = rng.uniform(0.5, 3.0), x = rng.uniform(-1.0, 1.0);
    const double h = i < ground_points ? 0.005 * rng.normal() : rng.uniform(0.05, 0.5);
    out.push_back((origin + f * along + x * Eigen::Vector3d::UnitX() + h * up).cast<float>());
  }
  return out;
}

double tilt_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

}  // namespace

TEST_CASE("ground: a plane tilted 10 degrees is found under clutter, within 0.3 degrees and 5 mm") {
  const GroundPlane<double> truth = sloped(10 * kDeg);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    GroundEstimator<float> est(GroundPlane<float>::level(0.3f));
    const GroundEstimate<float> g = est.estimate(ground_frame(truth, seed, 6000, 2000));
    CAPTURE(seed);
    REQUIRE(g.source == GroundSource::Fitted);
    CHECK(tilt_between(g.plane.up.cast<double>(), truth.up) < 0.3 * kDeg);
    CHECK(std::abs(g.plane.offset_m - truth.offset_m) < 0.005);
    CHECK(g.tilt_rad == doctest::Approx(10 * kDeg).epsilon(0.03));
    CHECK(g.inliers >= 5000);
    CHECK(est.prior().offset_m == g.plane.offset_m);  // the next frame starts here
  }
}

TEST_CASE("ground: no ground in the frame keeps the prior; a wall is refused by the tilt limit") {
  GroundEstimator<float> est(GroundPlane<float>::level(0.3f));
  // A wall 1 m ahead filling the view: a plane, but 90 degrees from up.
  Cloud<float> wall;
  SplitMix64 rng(3);
  for (int i = 0; i < 5000; ++i) wall.push_back({float(rng.uniform(-1, 1)), float(rng.uniform(-0.5, 0.3)), 1.0f});
  const GroundEstimate<float> w = est.estimate(wall);
  CHECK(w.source == GroundSource::Prior);
  CHECK(w.plane.offset_m == 0.3f);
  CHECK(w.inliers == 0);

  const GroundEstimate<float> fitted = est.estimate(ground_frame(sloped(5 * kDeg), 1, 6000, 0));
  REQUIRE(fitted.source == GroundSource::Fitted);
  const GroundEstimate<float> blind = est.estimate(Cloud<float>(100, Point3<float>::Constant(NAN)));
  CHECK(blind.source == GroundSource::Prior);
  CHECK(blind.candidates == 0);
  CHECK(blind.plane.offset_m == fitted.plane.offset_m);  // the last fitted plane, not the fixed one
  est.reset();
  CHECK(est.prior().offset_m == 0.3f);
  CHECK_THROWS_AS(GroundEstimator<float>(GroundPlane<float>::level(0.3f), {.max_tilt_rad = 0}), InvalidArgument);
  CHECK_THROWS_AS(GroundEstimator<float>(GroundPlane<float>{{0, -2, 0}, 0.3f}), InvalidArgument);
}

namespace {

// The true ground in the camera frame of a scene with `slope` and `pitch`.
GroundPlane<double> true_ground(const sim::Scene& scene, double slope) {
  const Eigen::Vector3d up_W(0, -std::cos(slope), -std::sin(slope));  // the plane passes the world origin
  const Eigen::Isometry3d T_camera_world = scene.T_world_camera.inverse();
  const Eigen::Vector3d up_C = T_camera_world.linear() * up_W;
  return {up_C, -up_C.dot(T_camera_world.translation())};
}

}  // namespace

TEST_CASE("ground in simulation: slopes of 5-15 degrees and a camera pitched 10, each within 1 degree and 1 cm") {
  const sim::DepthCamera camera = small_camera();
  for (const auto& angles :
       {std::pair{5.0, 0.0}, std::pair{10.0, 0.0}, std::pair{15.0, 0.0}, std::pair{0.0, 10.0}, std::pair{10.0, 10.0}}) {
    const double slope = angles.first, pitch = angles.second;  // CAPTURE cannot take structured bindings
    for (std::uint64_t seed : {1, 2}) {
      sim::SceneSettings ss;
      ss.ground_slope_rad = slope * kDeg;
      ss.camera_pitch_rad = pitch * kDeg;
      const sim::Scene scene = sim::make_scene(sim::ObjectKind::Shrub, seed, sim::Backdrop::Open, ss);
      const GroundPlane<double> truth = true_ground(scene, ss.ground_slope_rad);
      GroundEstimator<float> est(GroundPlane<float>::level(0.3f));
      const GroundEstimate<float> g = est.estimate(camera.render(scene.world, scene.T_world_camera, seed));
      CAPTURE(slope);
      CAPTURE(pitch);
      CAPTURE(seed);
      REQUIRE(g.source == GroundSource::Fitted);
      CHECK(tilt_between(g.plane.up.cast<double>(), truth.up) < 1 * kDeg);
      CHECK(std::abs(g.plane.offset_m - truth.offset_m) < 0.01);
    }
  }
}
