// The scene check's view cells (agent/view_cells.hpp) are the atan2 formula's: on random directions, over a sweep
// of the angles, a few roundings either side of every cell edge, for the default cell and others; none behind.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>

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
// either side of every k cell_rad - pi/2, on either axis, at two depths.
int edge_mismatches(const ViewCells& view) {
  int wrong = 0;
  for (int k = 0; k <= view.cells_per_axis(); ++k) {
    double a = k * view.cell_rad() - kPi / 2;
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
  // The default (0.07 rad), the settings' bounds, and a cell_rad just above pi / 44, whose last edge lies near pi/2.
  for (const double cell_rad : {0.07, 0.01, 0.5, 0.123456789, kPi / 44.0000001, 0.3}) {
    CAPTURE(cell_rad);
    const ViewCells view(cell_rad);
    CHECK(view.cells_per_axis() == int(std::ceil(kPi / cell_rad)));
    CHECK(edge_mismatches(view) == 0);
    CHECK(random_mismatches(view, 7) == 0);
  }
}

TEST_CASE("view cells: worked directions, and none behind the camera") {
  const ViewCells view(0.07);  // 45 cells a side
  REQUIRE(view.cells_per_axis() == 45);
  // Straight ahead: both angles 0, cell floor((pi/2) / 0.07) = 22 on each axis.
  CHECK(view.cell({0, 0, 1}) == 22 * 45 + 22);
  // 30 degrees to the right (x), 10 degrees down (y): floor((pi/6 + pi/2) / 0.07) = 29, floor((pi/18 + pi/2) / 0.07) = 24.
  CHECK(view.cell({std::tan(kPi / 6), std::tan(kPi / 18), 1}) == 24 * 45 + 29);
  // At the edge of the view the angle clamps to the last cell.
  CHECK(view.cell({1e9, -1e9, 1}) == 0 * 45 + 44);
  CHECK(view.cell({0, 0, 0}) == -1);
  CHECK(view.cell({0, 0, -1}) == -1);
  CHECK(view.cell({1, 1, -0.0}) == -1);
  CHECK_THROWS(ViewCells(0.0));
  CHECK_THROWS(ViewCells(std::nan("")));
}
