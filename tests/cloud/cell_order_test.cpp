// order_by_cell against an independent reference: each point's cell computed from the box by hand and a stable
// sort by it; the cases it leaves alone (too few points, a box with more cells than points, points not finite).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <feeler/cloud/cell_order.hpp>
#include <feeler/core/random.hpp>
#include <limits>
#include <vector>

using namespace feeler;

TEST_CASE("order_by_cell groups the points cell by cell, each cell's in their input order") {
  SplitMix64 g(21);
  Cloud<float> pts;
  for (int i = 0; i < 5000; ++i) {
    const float z = g.uniformf(), y = g.uniformf(), x = g.uniformf();
    pts.push_back({-0.4f + 0.9f * x, -0.6f + 0.6f * y, 1.0f + 0.5f * z});
  }
  const float cell = 0.1f;
  // The reference: (ix, iy, iz) from the lowest corner, z slowest; stable_sort keeps each cell's input order.
  float lo[3] = {1e9f, 1e9f, 1e9f};
  for (const auto& p : pts)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]);
  const auto key = [&](const Point3<float>& p) {
    long k[3];
    for (int a = 0; a < 3; ++a) k[a] = static_cast<long>(std::floor((double(p[a]) - lo[a]) / double(cell)));
    return std::vector<long>{k[2], k[1], k[0]};
  };
  std::vector<std::size_t> order(pts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(pts[a]) < key(pts[b]); });
  Cloud<float> want;
  for (std::size_t i : order) want.push_back(pts[i]);
  Cloud<float> got = pts, scratch;
  REQUIRE(order_by_cell(got, cell, scratch));
  CHECK(got == want);
  // Again with the scratch buffer kept from the first call: the same.
  Cloud<float> again = pts;
  REQUIRE(order_by_cell(again, cell, scratch));
  CHECK(again == want);
}

TEST_CASE("order_by_cell leaves what it cannot order as it is") {
  Cloud<float> scratch;
  Cloud<float> one{{1, 2, 3}};
  CHECK_FALSE(order_by_cell(one, 0.1f, scratch));
  Cloud<float> spread{{0, 0, 0}, {10, 10, 10}, {5, 5, 5}};  // 101^3 cells for 3 points
  const Cloud<float> spread0 = spread;
  CHECK_FALSE(order_by_cell(spread, 0.1f, scratch));
  CHECK(spread == spread0);
  constexpr float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (float bad : {nan, inf}) {
    Cloud<float> with_bad{{0, 0, 0}, {bad, 0, 0}, {0.05f, 0, 0}, {0.01f, 0, 0}};
    CHECK_FALSE(order_by_cell(with_bad, 0.1f, scratch));
    CHECK(with_bad[2].x() == 0.05f);
  }
  Cloud<float> empty;
  CHECK_FALSE(order_by_cell(empty, 0.1f, scratch));
  Cloud<float> pts{{0, 0, 0}, {0.5f, 0, 0}};
  CHECK_THROWS_AS(order_by_cell(pts, 0.0f, scratch), InvalidArgument);
  CHECK_THROWS_AS(order_by_cell(pts, 0.1f, pts), InvalidArgument);  // scratch is another vector
}

TEST_CASE("order_by_cell sorts when the box has as many cells as points, not more") {
  // Cells 0.125 wide and points on multiples of 1/16: every quotient exact.
  Cloud<float> scratch;
  Cloud<float> two{{0.1875f, 0, 0}, {0.0625f, 0, 0}};  // 2 cells, 2 points
  REQUIRE(order_by_cell(two, 0.125f, scratch));
  CHECK(two == Cloud<float>{{0.0625f, 0, 0}, {0.1875f, 0, 0}});
  Cloud<float> three_cells{{0.3125f, 0, 0}, {0.0625f, 0, 0}};  // 3 cells, 2 points
  CHECK_FALSE(order_by_cell(three_cells, 0.125f, scratch));
  CHECK(three_cells[0].x() == 0.3125f);
  Cloud<float> same(5, Point3<float>(1, 2, 3));  // one cell
  REQUIRE(order_by_cell(same, 0.1f, scratch));
  CHECK(same == Cloud<float>(5, Point3<float>(1, 2, 3)));
}

TEST_CASE("order_by_cell on double points: cells in z, then y, then x") {
  // Cells 0.125 wide from (1/16, 1/16, 1/16): a = 1/16 is in cell 0, b = 3/16 in cell 1, c = 0.07 in cell 0.
  const double a = 0.0625, b = 0.1875, c = 0.07;
  Cloud<double> pts{{a, a, b}, {b, a, a}, {a, b, a}, {a, a, a}, {b, b, b}, {c, c, c}, {b, b, a}, {a, b, b}};
  Cloud<double> scratch;
  REQUIRE(order_by_cell(pts, 0.125, scratch));
  // Cells (ix, iy, iz) in the order (0,0,0) twice, (1,0,0), (0,1,0), (1,1,0), (0,0,1), (0,1,1), (1,1,1), each
  // cell's points as they came.
  const Cloud<double> want{{a, a, a}, {c, c, c}, {b, a, a}, {a, b, a}, {b, b, a}, {a, a, b}, {a, b, b}, {b, b, b}};
  CHECK(pts == want);
}
