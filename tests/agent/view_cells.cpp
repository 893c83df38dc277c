// The scene check's view cells (agent/view_cells.hpp) are the atan2 formula's: on random directions, over a sweep
// of the angles, a few roundings either side of every cell edge, for the default cell and others; none behind.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "feeler/agent/view_cells.hpp"

using feeler::ViewCells;

namespace {

constexpr double kPi = 3.14159265358979323846;
#ifdef FEELER_TEST_SANITIZER_PASS  // memory errors follow the code path, which a tenth of the directions all take
constexpr int kDirections = 10000, kSweep = 40000;
#else
constexpr int kDirections = 100000, kSweep = 400000;
#endif

// Mismatches against the atan2 formula over directions (u, v, z) with u / z = tan(a) for angles a a few roundings
// either side of every edge the cells found, and of every k cell_rad - pi/2, on either axis, at two depths.
int edge_mismatches(const ViewCells& view) {
  std::vector<double> around = view.edges();
  for (int k = 0; k <= view.cells_per_axis(); ++k) around.push_back(k * view.cell_rad() - kPi / 2);
  int wrong = 0;
  for (double a : around) {
    for (int step = 0; step < 40; ++step) a = std::nextafter(a, -10.0);
    for (int step = 0; step < 80; ++step, a = std::nextafter(a, 10.0)) {
      if (!(std::abs(a) < kPi / 2)) continue;
      for (const double z : {1.0, 0.37}) {
        const double u = z * std::tan(a);
        for (const Eigen::Vector3d& p : {Eigen::Vector3d(u, 0.1, z), Eigen::Vector3d(-0.2, u, z)})
          wrong += view.cell(p) != view.cell_by_atan2(p);
      }
    }
  }
  return wrong;
}

int random_mismatches(const ViewCells& view, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), depth(1e-3, 5.0), exponent(-12.0, 6.0);
  int wrong = 0;
  for (int i = 0; i < kDirections; ++i) {
    const double z = depth(rng);
    // Mostly within the view, some at any slope up to 1e6 (directions near the side of the half space).
    const double sx = i % 4 ? unit(rng) * 3 : std::copysign(std::pow(10.0, exponent(rng)), unit(rng));
    const double sy = i % 5 ? unit(rng) * 3 : std::copysign(std::pow(10.0, exponent(rng)), unit(rng));
    const Eigen::Vector3d p(sx * z, sy * z, z);
    wrong += view.cell(p) != view.cell_by_atan2(p);
  }
  // And a sweep of the angles across the half space, on either axis.
  for (int i = 0; i < kSweep; ++i) {
    const double t = std::tan(-kPi / 2 + (i + 0.5) * kPi / kSweep);
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(t, 0.3, 1), Eigen::Vector3d(0.3, t, 1)})
      wrong += view.cell(p) != view.cell_by_atan2(p);
  }
  return wrong;
}

}  // namespace

TEST_CASE("view cells: the cell of a direction is the atan2 formula's, at random and at every edge") {
  // The default (0.07 rad), the settings' bounds, others, sizes with an edge at angle 0 (pi / 36, pi / 8, pi / 2),
  // and pi / 44.001, whose last edge lies 7e-5 short of pi/2 (tangent 1.4e4, the fast path still on).
  for (const double cell_rad : {0.07, 0.01, 0.5, 0.123456789, 0.3, kPi / 36, kPi / 8, kPi / 2, kPi / 44.001}) {
    CAPTURE(cell_rad);
    const ViewCells view(cell_rad);
    CHECK(view.cells_per_axis() == int(std::ceil(kPi / cell_rad)));
    CHECK(view.edges().size() == std::size_t(view.cells_per_axis() - 1));
    CHECK_FALSE(view.exact_only());
    CHECK(edge_mismatches(view) == 0);
    CHECK(random_mismatches(view, 7) == 0);
  }
}

TEST_CASE("view cells: an edge within 1e-6 of pi/2 sends every point to atan2, with the same cells") {
  const ViewCells view(kPi / 44.0000001);  // its last edge's tangent is about 1.4e8
  CHECK(view.exact_only());
  CHECK(edge_mismatches(view) == 0);
  CHECK(random_mismatches(view, 8) == 0);
}

TEST_CASE("view cells: worked directions, and none behind the camera") {
  const ViewCells view(0.07);  // 45 cells a side
  REQUIRE(view.cells_per_axis() == 45);
  // Straight ahead: both angles 0, cell floor((pi/2) / 0.07) = 22 on each axis.
  CHECK(view.cell({0, 0, 1}) == 22 * 45 + 22);
  // 30 degrees right (x), 10 degrees down (y): floor((pi/6 + pi/2) / 0.07) = 29, floor((pi/18 + pi/2) / 0.07) = 24.
  CHECK(view.cell({std::tan(kPi / 6), std::tan(kPi / 18), 1}) == 24 * 45 + 29);
  // At the edge of the view the angle clamps to the last cell.
  CHECK(view.cell({1e9, -1e9, 1}) == 0 * 45 + 44);
  CHECK(view.cell({0, 0, 0}) == -1);
  CHECK(view.cell({0, 0, -1}) == -1);
  CHECK(view.cell({1, 1, -0.0}) == -1);
  CHECK(view.cell({std::nan(""), 0, 1}) == -1);
  CHECK(view.cell({0, std::nan(""), 1}) == -1);
  CHECK(view.cell({HUGE_VAL, 0, 1}) == 22 * 45 + 44);  // an infinite slope is the edge of the view
  CHECK_THROWS(ViewCells(0.0));
  CHECK_THROWS(ViewCells(1e-4));
  CHECK_THROWS(ViewCells(4.0));
  CHECK_THROWS(ViewCells(std::nan("")));
}
