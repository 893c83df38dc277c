// The greedy spacing's grid, with its cells in a dense array (bound) and in a table, against every accepted
// point tested by brute force.
#include <doctest/doctest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "feeler/planner/detail/spacing_grid.hpp"
#include "fixtures.hpp"

namespace {
using feeler::Point3;
using feeler::VoxelTable;

/// The earliest of `accepted` closer than `spacing` to p, or npos.
std::uint32_t brute_conflict(const std::vector<Point3<float>>& accepted, const Point3<float>& p, float spacing) {
  for (std::uint32_t a = 0; a < accepted.size(); ++a)
    if ((accepted[a] - p).squaredNorm() < spacing * spacing) return a;
  return VoxelTable::npos;
}
}  // namespace

TEST_CASE("SpacingGrid: the dense cells, with their cells found ahead or not, and the table answer as brute force") {
  std::mt19937_64 g(11);
  for (float spacing : {0.05f, 0.013f}) {
    // A box of 18 x 12 x 10 spacings (0.9 x 0.6 x 0.5 m at 5 cm), and points on a lattice, where distances tie
    // with the spacing exactly.
    for (bool lattice : {false, true}) {
      CAPTURE(spacing);
      CAPTURE(lattice);
      std::vector<Point3<float>> points;
      for (int i = 0; i < 3000; ++i) {
        if (lattice)
          points.emplace_back(spacing * float(i % 17), spacing * float(i / 17 % 13), spacing * float(i / 221));
        else
          points.emplace_back(spacing * float(feeler::test::uniform(g, -8, 10)),
                              spacing * float(feeler::test::uniform(g, 2, 14)),
                              spacing * float(feeler::test::uniform(g, 6, 16)));
      }
      Point3<float> lo = points[0], hi = lo;
      for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      // `ahead` takes each point's dense cell found first, as the planner's kinematics find it ahead of the greedy.
      feeler::detail::SpacingGrid<float> dense(spacing), table(spacing), ahead(spacing);
      dense.bound(lo, hi);
      ahead.bound(lo, hi);
      REQUIRE(dense.dense());
      REQUIRE(!table.dense());
      std::vector<std::size_t> cells;  // every point's cell, found before any is accepted
      for (const auto& p : points) cells.push_back(ahead.dense_cell(p));
      std::vector<Point3<float>> accepted;
      std::size_t conflicts = 0, k = 0;
      for (const auto& p : points) {
        const std::uint32_t want = brute_conflict(accepted, p, spacing);
        REQUIRE(dense.conflict(p) == want);
        REQUIRE(table.conflict(p) == want);
        const std::size_t cell = cells[k++];
        REQUIRE(ahead.conflict_in(cell, p) == want);
        if (want != VoxelTable::npos) {
          ++conflicts;
          continue;
        }
        CHECK(dense.insert(p) == accepted.size());
        CHECK(table.insert(p) == accepted.size());
        CHECK(ahead.insert_in(cell, p) == accepted.size());
        accepted.push_back(p);
      }
      CHECK(conflicts > 0);  // both answers were exercised
      CHECK(accepted.size() > 10);
    }
  }
}

TEST_CASE("SpacingGrid: a point just inside the spacing of an accepted one, in each of the 26 directions") {
  // Accepted points 3 spacings apart, each at a random place in its cell; each probe lies 0.99 spacing from one
  // of them, so it conflicts with that one alone, from whichever neighbouring cell it falls in.
  std::mt19937_64 g(12);
  const float spacing = 0.05f;
  std::vector<Point3<float>> accepted;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 4; ++k)
        accepted.emplace_back(3 * spacing * (float(i) + float(feeler::test::uniform(g, 0, 0.3))),
                              3 * spacing * (float(j) + float(feeler::test::uniform(g, 0, 0.3))),
                              3 * spacing * (float(k) + float(feeler::test::uniform(g, 0, 0.3))));
  Point3<float> lo = accepted[0], hi = lo;
  for (const auto& p : accepted) lo = lo.cwiseMin(p - Point3<float>::Constant(spacing));
  for (const auto& p : accepted) hi = hi.cwiseMax(p + Point3<float>::Constant(spacing));
  feeler::detail::SpacingGrid<float> dense(spacing), table(spacing);
  dense.bound(lo, hi);
  REQUIRE(dense.dense());
  for (const auto& p : accepted) dense.insert(p), table.insert(p);
  std::size_t probes = 0;
  for (std::uint32_t a = 0; a < accepted.size(); ++a)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Point3<float> d{static_cast<float>(dx), static_cast<float>(dy), static_cast<float>(dz)};
          const Point3<float> p = accepted[a] + d * (0.99f * spacing / d.norm());
          CAPTURE(a);
          REQUIRE(brute_conflict(accepted, p, spacing) == a);
          CHECK(dense.conflict(p) == a);
          CHECK(table.conflict(p) == a);
          ++probes;
        }
  CHECK(probes == 26 * accepted.size());
}

TEST_CASE("SpacingGrid: a box too large for the dense cells, or whose cells leave 32 bits, keeps the table") {
  feeler::detail::SpacingGrid<float> grid(0.05f);
  grid.bound(Point3<float>(-1000, -1000, -1000), Point3<float>(1000, 1000, 1000));  // 40,000^3 cells
  CHECK(!grid.dense());
  const Point3<float> a(999, -999, 0), b(999.03f, -999, 0), c(0, 0, 0);
  CHECK(grid.conflict(a) == VoxelTable::npos);
  CHECK(grid.insert(a) == 0);
  CHECK(grid.conflict(b) == 0);
  CHECK(grid.conflict(c) == VoxelTable::npos);
}

TEST_CASE("SpacingGrid: bound() after an insert, or with no spacing, changes nothing") {
  feeler::detail::SpacingGrid<float> grid(0.05f), none(0.0f);
  grid.insert(Point3<float>(0, 0, 0));
  grid.bound(Point3<float>(0, 0, 0), Point3<float>(1, 1, 1));
  CHECK(!grid.dense());
  CHECK(grid.conflict(Point3<float>(0.01f, 0, 0)) == 0);
  none.bound(Point3<float>(0, 0, 0), Point3<float>(1, 1, 1));
  CHECK(!none.dense());
  CHECK(none.conflict(Point3<float>(0, 0, 0)) == VoxelTable::npos);
  // Cells beyond 32 bits (1e6 m at a spacing of 0.1 mm): the table, as the planner's points never get there.
  feeler::detail::SpacingGrid<float> fine(1e-4f);
  fine.bound(Point3<float>(0, 0, 0), Point3<float>(1e6f, 0, 0));
  CHECK(!fine.dense());
}
