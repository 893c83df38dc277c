// The simulated depth camera: exact geometry without noise, the noise and quantisation models,
// invalid pixels, determinism per seed.
#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <limits>

#include "feeler/sim/depth_camera.hpp"
#include "feeler/sim/world.hpp"
#include "support/sim_fixtures.hpp"

using namespace feeler::sim;
using feeler::test::kIdentity;

namespace {

World plane_at(double z_m) {
  World w;
  w.add({Plane{{0, 0, z_m}, {0, 0, -1}}, Material::Rigid});
  return w;
}

DepthCamera::Settings clean() {
  DepthCamera::Settings s;
  s.noise_base_m = 0;
  s.noise_quadratic_per_m = 0;
  s.disparity_step_px = 0;
  s.blob_fraction = 0;
  s.edge_drop_probability = 0;
  return s;
}

std::size_t count_valid(const feeler::Cloud<float>& c) {
  std::size_t n = 0;
  for (const auto& p : c) n += std::isfinite(p.z()) ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("a fronto-parallel plane renders at its depth with pinhole geometry") {
  const DepthCamera cam(clean());
  const auto cloud = cam.render(plane_at(1.5), kIdentity, 1);
  REQUIRE(cloud.size() == 640u * 480u);
  REQUIRE(count_valid(cloud) == cloud.size());
  for (int v : {0, 100, 239, 479}) {
    for (int u : {0, 320, 639}) {
      const auto& p = cloud[static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)];
      CHECK(p.z() == doctest::Approx(1.5).epsilon(1e-6));
      CHECK(p.x() == doctest::Approx((u - 319.5) / 525.0 * 1.5).epsilon(1e-5));
      CHECK(p.y() == doctest::Approx((v - 239.5) / 525.0 * 1.5).epsilon(1e-5));
    }
  }
}

TEST_CASE("the camera pose moves the view: a camera 0.5 m forward sees the plane 0.5 m nearer") {
  const DepthCamera cam(clean());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.2, -0.3, 0.5);
  const auto cloud = cam.render(plane_at(2.0), T, 1);
  CHECK(cloud[240 * 640 + 320].z() == doctest::Approx(1.5).epsilon(1e-6));
}

TEST_CASE("axial noise has zero mean and the Kinect sigma(z)") {
  auto s = clean();
  s.noise_base_m = 0.0012;
  s.noise_quadratic_per_m = 0.0019;
  const DepthCamera cam(s);
  for (double z : {0.8, 2.0}) {
    const auto cloud = cam.render(plane_at(z), kIdentity, 7);
    double sum = 0, sum2 = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < cloud.size(); i += 7) {  // the plane's true depth is z at every pixel
      const double e = cloud[i].z() - z;
      sum += e, sum2 += e * e, ++n;
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    const double sigma = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
    CHECK(cam.noise_sigma_m(z) == doctest::Approx(sigma));
    CHECK(std::abs(mean) < 5 * sigma / std::sqrt(static_cast<double>(n)));
    CHECK(sd == doctest::Approx(sigma).epsilon(0.03));
  }
}

TEST_CASE("quantisation puts depths on the disparity grid, with steps growing as z^2") {
  auto s = clean();
  s.disparity_step_px = 0.125;
  const DepthCamera cam(s);
  const double fb = 525 * 0.075;
  for (double z : {0.7, 1.3, 3.1}) {
    const auto cloud = cam.render(plane_at(z), kIdentity, 3);
    const double d = fb / cloud[1000].z();
    CHECK(std::abs(d / 0.125 - std::round(d / 0.125)) < 1e-3);
    CHECK(std::abs(cloud[1000].z() - z) <= 0.5 * z * z * 0.125 / fb * 1.01);  // half a step at most
  }
}

TEST_CASE("default frames: invalid pixels are a few percent, out of range gives no return") {
  const DepthCamera cam;
  const auto cloud = cam.render(plane_at(1.5), kIdentity, 42);
  const double invalid = 1.0 - static_cast<double>(count_valid(cloud)) / cloud.size();
  CHECK(invalid > 0.005);
  CHECK(invalid < 0.06);
  CHECK(count_valid(cam.render(plane_at(5.0), kIdentity, 1)) == 0);  // beyond max_range_m
  CHECK(count_valid(cam.render(plane_at(0.3), kIdentity, 1)) == 0);  // nearer than min_range_m
  CHECK(count_valid(cam.render(World{}, kIdentity, 1)) == 0);        // nothing to see
}

TEST_CASE("depth edges drop pixels on the far side only") {
  auto s = clean();
  s.edge_drop_probability = 1.0;
  const DepthCamera cam(s);
  World w = plane_at(2.0);
  w.add({feeler::sim::Box{{0, 0, 1.0}, Eigen::Matrix3d::Identity(), {0.2, 0.2, 0.05}}, Material::Rigid});
  const auto ideal = cam.render_ideal_depth(w, kIdentity);
  const auto cloud = cam.sense(ideal, 5);
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (std::isfinite(cloud[i].z())) continue;
    ++dropped;
    CHECK(ideal[i] == doctest::Approx(2.0));  // the background beside the box, never the box itself
  }
  // The box's outline: about 2 * (w + h) pixels at 0.95 m.
  const double outline = 2 * 2 * (0.4 * 525 / 0.95);
  CHECK(dropped > 0.8 * outline);
  CHECK(dropped < 1.3 * outline);
}

TEST_CASE("same seed, same frame; another seed, another frame") {
  const DepthCamera cam;
  World w = plane_at(1.2);
  w.add(make_ground());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().y() = -0.3;
  const auto a = cam.render(w, T, 9), b = cam.render(w, T, 9), c = cam.render(w, T, 10);
  REQUIRE(a.size() == b.size());
  std::size_t same_ab = 0, same_ac = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto eq = [](const auto& p, const auto& q) {
      return (std::isnan(p.z()) && std::isnan(q.z())) || (p.array() == q.array()).all();
    };
    same_ab += eq(a[i], b[i]) ? 1 : 0;
    same_ac += eq(a[i], c[i]) ? 1 : 0;
  }
  CHECK(same_ab == a.size());
  CHECK(same_ac < a.size() * 9 / 10);
}

TEST_CASE("extra bodies are drawn: a tip sphere shows at its projection") {
  const DepthCamera cam(clean());
  const Body tip{Ellipsoid{{0.1, 0.05, 0.8}, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(0.02)}};
  const Body extra[] = {tip};
  const auto cloud = cam.render(plane_at(2.0), kIdentity, 1, extra);
  const int u = static_cast<int>(std::lround(525 * 0.1 / 0.8 + 319.5)),
            v = static_cast<int>(std::lround(525 * 0.05 / 0.8 + 239.5));
  CHECK(cloud[static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)].z() ==
        doctest::Approx(0.78).epsilon(2e-3));
}

TEST_CASE("settings are validated") {
  DepthCamera::Settings s;
  s.fx_px = 0;
  CHECK_THROWS_AS(DepthCamera{s}, feeler::InvalidArgument);
  s = {};
  s.min_range_m = 5;
  CHECK_THROWS_AS(DepthCamera{s}, feeler::InvalidArgument);
  s = {};
  s.blob_fraction = 1.5;
  CHECK_THROWS_AS(DepthCamera{s}, feeler::InvalidArgument);
  CHECK_THROWS_AS(DepthCamera().sense(std::vector<double>(10, 1.0), 1), feeler::InvalidArgument);
}
