// Scoring parcels against hand-computed values, and the grid radius counts against brute force.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "feeler/cloud/neighbor_count.hpp"
#include "feeler/planner/scoring.hpp"
#include "fixtures.hpp"

using namespace feeler;

namespace {
template <class S>
std::vector<std::uint32_t> brute_counts(const Cloud<S>& c, S r) {
  std::vector<std::uint32_t> out(c.size(), 0);
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = 0; j < c.size(); ++j) {
      const S dx = c[i].x() - c[j].x(), dy = c[i].y() - c[j].y(), dz = c[i].z() - c[j].z();
      out[i] += ((dx * dx + dy * dy) + dz * dz) < r * r;
    }
  return out;
}
}  // namespace

TEST_CASE_TEMPLATE("grid radius counts equal brute force and nanoflann", S, float, double) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Cloud<S> c = test::random_bush<S>(700, seed);
    // Ties: an exact lattice at the radius spacing, plus duplicates.
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) c.emplace_back(S(0.05) * S(i), S(0.05) * S(j), S(1));
    c.push_back(c.front());
    c.push_back(c.front());
    const S r = S(0.05);
    const auto grid = detail::grid_radius_counts(c, r);
    REQUIRE(grid.has_value());
    CHECK(*grid == brute_counts(c, r));
    CHECK(*grid == radius_neighbor_counts_kdtree(c, r).counts);
    CHECK(*grid == radius_neighbor_counts(c, r).counts);
  }
}

TEST_CASE("grid radius counts: empty, single, far away") {
  CHECK(detail::grid_radius_counts(Cloud<float>{}, 0.05f)->empty());
  CHECK(*detail::grid_radius_counts(Cloud<float>{{1, 2, 3}}, 0.05f) == std::vector<std::uint32_t>{1});
  CHECK_FALSE(detail::grid_radius_counts(Cloud<float>{{3e8f, 0, 0}}, 0.05f).has_value());  // cell leaves 32 bits
}

TEST_CASE("sparse bush: parcels and scores computed by hand") {
  // h = 0.3 - y: heights 0, 0, 0.1, 0.1, 0.3. Only P0-P1 are closer than r_n = 5 cm (3 cm).
  const Cloud<double> bush = {
      {0.00, 0.30, 0.60}, {0.03, 0.30, 0.60}, {0.20, 0.20, 0.60}, {-0.20, 0.20, 0.60}, {0.01, 0.00, 0.60}};
  const PlannerSettings<double> s;  // a = 0.3, b = 0.3, g = 0.4, joint 0.3 m, r_n = 5 cm
  const auto sc = score_points(bush, s);
  // Centroid: x = (0 + 0.03 + 0.2 - 0.2 + 0.01) / 5 = 0.008, y = 1.0 / 5 = 0.2, z = 0.6.
  CHECK(sc.centroid_A.x() == doctest::Approx(0.008));
  CHECK(sc.centroid_A.y() == doctest::Approx(0.2));
  CHECK(sc.centroid_A.z() == doctest::Approx(0.6));
  CHECK(sc.max_height_m == doctest::Approx(0.3));
  const double d[5] = {std::sqrt(0.008 * 0.008 + 0.01), std::sqrt(0.022 * 0.022 + 0.01), 0.192, 0.208,
                       std::sqrt(0.002 * 0.002 + 0.04)};
  CHECK(sc.max_centroid_distance_m == doctest::Approx(0.208));  // P3
  const double ch[5] = {1, 1, 2.0 / 3, 2.0 / 3, 0};
  const double crho[5] = {1, 1, 0.5, 0.5, 0.5};  // counts 2, 2, 1, 1, 1 over n_max = 2
  CHECK(sc.neighbors == std::vector<std::uint32_t>{2, 2, 1, 1, 1});
  CHECK(sc.max_neighbors == 2);
  for (int i = 0; i < 5; ++i) {
    CAPTURE(i);
    const double cd = 1 - d[i] / 0.208;
    CHECK(sc.height[i] == doctest::Approx(ch[i]));
    CHECK(sc.centroid[i] == doctest::Approx(cd));
    CHECK(sc.density[i] == doctest::Approx(crho[i]));
    CHECK(sc.total[i] == doctest::Approx(0.3 * ch[i] + 0.3 * cd + 0.4 * crho[i]));
  }
  // By hand: P0 0.8553, P1 0.8523, P2 0.4231, P3 0.4, P4 0.2115.
  CHECK(sc.total[0] == doctest::Approx(0.8553).epsilon(1e-3));
  CHECK(sc.total[4] == doctest::Approx(0.2115).epsilon(1e-3));
}

TEST_CASE_TEMPLATE("vertical cylinder (rigid log): parcels follow the analytic profile", S, float, double) {
  // Radius 0.1 m around x = 0, z = 0.6; heights 0 .. 0.4 m in 1 cm rings of 64 points.
  const double R = 0.1, H = 0.4;
  Cloud<S> log;
  for (int j = 0; j <= 40; ++j)
    for (int k = 0; k < 64; ++k) {
      const double t = 2 * std::numbers::pi * k / 64;
      log.emplace_back(S(R * std::cos(t)), S(0.3 - 0.01 * j), S(0.6 + R * std::sin(t)));
    }
  PlannerSettings<S> s;
  s.weight_height = S(0.5);
  s.weight_centroid = S(0.5);
  s.weight_density = S(0);
  const auto sc = score_points(log, s);
  const double dmax = std::sqrt(R * R + (H / 2) * (H / 2));
  CHECK(std::abs(double(sc.centroid_A.x())) < 1e-5);
  CHECK(sc.centroid_A.y() == doctest::Approx(0.1));
  CHECK(sc.max_centroid_distance_m == doctest::Approx(dmax).epsilon(1e-5));
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double h = 0.01 * double(i / 64);
    const double ch = 1 - h / H, cd = 1 - std::sqrt(R * R + (h - H / 2) * (h - H / 2)) / dmax;
    CHECK(double(sc.height[i]) == doctest::Approx(ch).epsilon(1e-4));
    CHECK(double(sc.centroid[i]) == doctest::Approx(cd).epsilon(1e-4));
  }
  // d/dh [0.5 (1 - h/H) + 0.5 (1 - sqrt(R^2 + (H/2 - h)^2) / dmax)] = 0 at H/2 - h = 0.0674:
  // h = 0.1326, so the ring at 13 cm holds the best points.
  std::size_t best = 0;
  for (std::size_t i = 0; i < log.size(); ++i)
    if (sc.total[i] > sc.total[best]) best = i;
  CHECK(best / 64 == 13);

  // Density: the rings at the rims have truncated neighbourhoods, the middle ones full ones.
  const auto counts = radius_neighbor_counts(log, s.neighbor_radius_m).counts;
  CHECK(sc.neighbors == counts);
  CHECK(sc.density[0] < sc.density[20 * 64]);
  CHECK(double(*std::max_element(sc.density.begin(), sc.density.end())) == doctest::Approx(1));
}

TEST_CASE("scoring: settings are validated") {
  PlannerSettings<float> s;
  s.weight_height = 0.5f;  // sum 1.2
  CHECK_THROWS_AS(score_points(Cloud<float>{{0, 0, 1}}, s), InvalidArgument);
  CHECK_THROWS_AS(score_points(Cloud<float>{{0, NAN, 1}}, PlannerSettings<float>{}), InvalidArgument);
  CHECK(score_points(Cloud<float>{}, PlannerSettings<float>{}).total.empty());
}
