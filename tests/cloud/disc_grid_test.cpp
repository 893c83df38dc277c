// DiscGrid against a full scan in x and y: exactly the points within the radius, each with the float distance
// the scan computes, for an object-sized cloud, sparse points (cells a radius wide), points on the cells' edges
// and at the radius, a point in a cell's corner a hair either side of the radius, radii whose square is not a
// normal float and a wide sparse cloud whose box of cells is too large (the hashed fallback), double, queries
// far away or not finite, and an empty cloud. The same points by visit_within, and nearest_within's nearest
// against the scan's.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <feeler/cloud/disc_grid.hpp>
#include <feeler/core/random.hpp>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

using namespace feeler;

namespace disc_grid_test {

// Every (index, squared distance) the grid reports for q, sorted, against the scan's; z is never read.
template <class S>
void disc_query(const DiscGrid<S>& grid, const Cloud<S>& pts, S r, const Point3<S>& q) {
  std::vector<std::pair<std::uint32_t, S>> got, want;
  grid.for_each_within(q, [&](std::uint32_t j, S d2) { got.emplace_back(j, d2); });
  for (std::uint32_t j = 0; j < pts.size(); ++j) {
    const S dx = q.x() - pts[j].x(), dy = q.y() - pts[j].y();
    const S d2 = dx * dx + dy * dy;
    if (d2 < r * r) want.emplace_back(j, d2);
  }
  std::sort(got.begin(), got.end());
  REQUIRE(got == want);
  // The positions, through index(), are the same points.
  std::vector<std::uint32_t> by_position;
  grid.for_each_position_within(q, [&](std::size_t k, S) { by_position.push_back(grid.index(k)); });
  std::sort(by_position.begin(), by_position.end());
  REQUIRE(by_position.size() == want.size());
  for (std::size_t i = 0; i < want.size(); ++i) REQUIRE(by_position[i] == want[i].first);
  // visit_within: the same points, those in runs each within the radius and reported once.
  std::vector<std::uint32_t> visited;
  grid.visit_within(
      q, [&](std::size_t k, S) { visited.push_back(grid.index(k)); },
      [&](std::size_t from, std::size_t to) {
        REQUIRE(from < to);
        for (std::size_t k = from; k < to; ++k) visited.push_back(grid.index(k));
      });
  std::sort(visited.begin(), visited.end());
  REQUIRE(visited == by_position);
  // nearest_within: the scan's least (d2, index), skipping nothing, the nearest itself, or the first point.
  std::vector<std::uint32_t> skips{std::numeric_limits<std::uint32_t>::max(), 0};
  if (!want.empty())
    skips.push_back(std::min_element(want.begin(), want.end(), [](auto a, auto b) {
                      return std::pair(a.second, a.first) < std::pair(b.second, b.first);
                    })->first);
  for (std::uint32_t skip : skips) {
    std::optional<std::pair<std::uint32_t, S>> expected;
    for (const auto& [j, d2] : want)
      if (j != skip && (!expected || std::pair(d2, j) < std::pair(expected->second, expected->first)))
        expected = std::pair(j, d2);
    CAPTURE(skip);
    REQUIRE(grid.nearest_within(q, skip) == expected);
  }
}

template <class S>
void disc_check(const Cloud<S>& pts, S r, SplitMix64& g, S spread, int queries = 300) {
  const DiscGrid<S> grid(pts, r);
  REQUIRE(grid.size() == pts.size());
  for (int q = 0; q < queries; ++q) {
    Point3<S> c;
    if (q % 2 && !pts.empty()) {
      c = pts[g.below(pts.size())];
    } else {  // drawn into locals: the order of a call's arguments is unspecified
      const S z = S(g.uniform()), y = S(g.uniform()), x = S(g.uniform());
      c = spread * Point3<S>(x, y, z) - Point3<S>(S(0.1), S(0.1), 0) * spread;
    }
    CAPTURE(q);
    disc_query(grid, pts, r, c);
  }
}

}  // namespace disc_grid_test

using namespace disc_grid_test;

TEST_CASE("DiscGrid finds exactly the points within the radius in x and y") {
  SplitMix64 g(5);
  SUBCASE("an object: many points per cell, z ignored") {
    Cloud<float> object;
    for (int i = 0; i < 3000; ++i) {
      const float z = 10 * g.uniformf(), y = g.uniformf(), x = g.uniformf();
      object.push_back({x, y, z});
    }
    for (float r : {0.05f, 0.15f, 0.4f}) {
      REQUIRE(DiscGrid<float>(object, r).cells_per_radius() == 3);
      disc_check(object, r, g, 1.2f);
    }
  }
  SUBCASE("three copies of each point: a tie for the nearest goes to the lowest index") {
    Cloud<float> thrice;
    for (int i = 0; i < 1000; ++i) {
      const float y = g.uniformf(), x = g.uniformf();
      thrice.push_back({x, y, 0});
    }
    for (int i = 0; i < 1000; ++i) thrice.push_back(thrice[static_cast<std::size_t>(999 - i)]);  // 1999 - i
    for (int i = 0; i < 1000; ++i) thrice.push_back(thrice[static_cast<std::size_t>(i)]);        // 2000 + i
    const DiscGrid<float> grid(thrice, 0.1f);
    REQUIRE(grid.cells_per_radius() == 3);
    for (std::uint32_t i = 0; i < 1000; i += 7) {
      disc_query(grid, thrice, 0.1f, thrice[i]);
      CHECK(grid.nearest_within(thrice[i], i) == std::pair(1999 - i, 0.0f));
      CHECK(grid.nearest_within(thrice[i], 2000 + i) == std::pair(i, 0.0f));
    }
  }
  SUBCASE("sparse points: cells a radius wide") {
    Cloud<float> sparse;
    for (int i = 0; i < 200; ++i) {
      const float y = g.uniformf(), x = g.uniformf();
      sparse.push_back({10 * x, 10 * y, x});
    }
    REQUIRE(DiscGrid<float>(sparse, 0.3f).cells_per_radius() == 1);
    disc_check(sparse, 0.3f, g, 10.0f);
    REQUIRE(DiscGrid<float>(sparse, 1.5f).cells_per_radius() == 3);
    disc_check(sparse, 1.5f, g, 10.0f);
  }
  SUBCASE("points on the cells' edges and at the radius from each other") {
    // A lattice of pitch r / 3 from the origin: every point on or a rounding from a cell's corner, and pairs r
    // apart (3 pitches) or a rounding either side of it.
    const float r = 0.3f, pitch = r / 3;
    Cloud<float> lattice;
    for (int i = 0; i <= 12; ++i)
      for (int j = 0; j <= 12; ++j)
        lattice.push_back({pitch * static_cast<float>(i), pitch * static_cast<float>(j), 0});
    const DiscGrid<float> grid(lattice, r);
    for (const auto& p : lattice) disc_query(grid, lattice, r, p);
    for (const auto& p : lattice)
      for (float d : {std::nextafter(r, 0.0f), r, std::nextafter(r, 1.0f)})
        disc_query(grid, lattice, r, Point3<float>(p + Point3<float>(d, 0, 0)));
  }
  SUBCASE("a point in a cell's corner, a hair either side of the radius") {
    // Cells r / 3 wide from the origin (the lowest point). The float nearest a cell's corner inside the cell, and a
    // query r (1 + delta) from that corner: whether the cell is taken as wholly inside or wholly outside the disc is
    // decided within that hair. Half the trials take |delta| <= 2e-6, a few float roundings of a distance.
    const float r = 0.3f;
    const double cell = static_cast<double>(r) / 3;
    for (int trial = 0; trial < 4000; ++trial) {
      const int c = 1 + static_cast<int>(g.below(8)), d = 1 + static_cast<int>(g.below(8));
      const bool far_corner = trial % 2;
      const double theta = g.uniform(0.2, 1.37),
                   delta = trial % 4 < 2 ? g.uniform(-2e-3, 2e-3) : g.uniform(-2e-6, 2e-6);
      const double cx = cell * (c + far_corner), cy = cell * (d + far_corner);
      // Inside the cell: below a far corner, at or above a near one.
      const auto inside = [&](double v) {
        float f = static_cast<float>(v);
        if (far_corner)
          while (static_cast<double>(f) >= v) f = std::nextafter(f, -1.0f);
        else
          while (static_cast<double>(f) < v) f = std::nextafter(f, 2.0f);
        return f;
      };
      Cloud<float> pts{{0, 0, 0}, {1.2f, 1.2f, 0}, {inside(cx), inside(cy), 0}};
      for (int i = 0; i < 100; ++i) pts.push_back({1.25f, 1.25f, 0});  // dense enough for cells a third of r
      // The query below and to the left: the corner is the cell's nearest, or its farthest.
      const Point3<float> q(float(cx - r * (1 + delta) * std::cos(theta)),
                            float(cy - r * (1 + delta) * std::sin(theta)), 0);
      const DiscGrid<float> grid(pts, r);
      REQUIRE(grid.cells_per_radius() == 3);
      CAPTURE(trial);
      disc_query(grid, pts, r, q);
    }
    // Two found by a review: a point exactly r away (d2 == r2 in float), and one just beyond r in a cell whose far
    // corner lies a hair beyond r.
    const std::pair<Point3<float>, Point3<float>> cases[] = {
        {{0x1.99999ap-1f, 0x1.99999ap-2f, 0}, {0x1.66ad74p-1f, 0x1.df17fcp-4f, 0}},
        {{0x1.333332p-1f, 0x1.666666p-1f, 0}, {0x1.4a343ep-2f, 0x1.2c14acp-1f, 0}}};
    for (const auto& [point, query] : cases) {
      Cloud<float> pts{{0, 0, 0}, point};
      for (int i = 0; i < 200; ++i) pts.push_back({2, 2, 0});
      const DiscGrid<float> grid(pts, r);
      REQUIRE(grid.cells_per_radius() == 3);
      disc_query(grid, pts, r, query);
    }
  }
  SUBCASE("a radius whose square is not a normal float: the hashed fallback") {
    for (const auto& [pts, r] : {std::pair{Cloud<float>{{0, 0, 0}, {1e-26f, 0, 0}}, 1e-25f},
                                 std::pair{Cloud<float>{{0, 0, 0}, {3e19f, 3e19f, 0}}, 1e20f}}) {
      const DiscGrid<float> grid(pts, r);
      REQUIRE(grid.cells_per_radius() == 0);
      for (const auto& q : pts) disc_query(grid, pts, r, q);
      disc_query(grid, pts, r, Point3<float>(std::numeric_limits<float>::quiet_NaN(), 0, 0));
    }
  }
  SUBCASE("double") {
    Cloud<double> object;
    for (int i = 0; i < 2000; ++i) object.push_back({g.uniform(), g.uniform(), g.uniform()});
    REQUIRE(DiscGrid<double>(object, 0.1).cells_per_radius() == 3);
    disc_check(object, 0.1, g, 1.2);
    // Three copies of each point, the nearest's tie kept by the lowest index (double's own path).
    Cloud<double> thrice(object.begin(), object.begin() + 500);
    for (int copy = 0; copy < 2; ++copy) thrice.insert(thrice.end(), object.begin(), object.begin() + 500);
    const DiscGrid<double> grid(thrice, 0.1);
    for (std::uint32_t i = 0; i < 500; i += 3) {
      disc_query(grid, thrice, 0.1, thrice[i]);
      CHECK(grid.nearest_within(thrice[i], i) == std::pair(500 + i, 0.0));
      CHECK(grid.nearest_within(thrice[i], 500 + i) == std::pair(i, 0.0));
    }
  }
  SUBCASE("far from the origin") {
    Cloud<float> far;
    for (int i = 0; i < 500; ++i) {
      const float y = g.uniformf(), x = g.uniformf();
      far.push_back({1000 + 2 * x, -500 + 2 * y, 3});
    }
    const DiscGrid<float> grid(far, 0.2f);
    for (int q = 0; q < 200; ++q) disc_query(grid, far, 0.2f, far[g.below(far.size())]);
  }
  SUBCASE("a box of cells too large for the dense grid: the hashed fallback, same neighbours") {
    Cloud<float> wide;
    for (int i = 0; i < 300; ++i) {
      const float y = g.uniformf(), x = g.uniformf();
      wide.push_back({1000 * x, 1000 * y, 5 * x});
    }
    REQUIRE(DiscGrid<float>(wide, 2.0f).cells_per_radius() == 0);
    disc_check(wide, 2.0f, g, 1000.0f);
    REQUIRE(DiscGrid<float>(wide, 60.0f).cells_per_radius() == 1);  // a few cells: the dense grid
    disc_check(wide, 60.0f, g, 1000.0f);
  }
  SUBCASE("queries far away, not finite; one point; no points") {
    Cloud<float> one{{0.5f, 0.5f, 0}};
    const DiscGrid<float> grid(one, 0.1f);
    constexpr float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    for (const Point3<float>& q : {Point3<float>(3e38f, -3e38f, 0), Point3<float>(inf, 0.5f, 0),
                                   Point3<float>(0.5f, nan, 0), Point3<float>(0.55f, 0.45f, 7)})
      disc_query(grid, one, 0.1f, q);
    const DiscGrid<float> empty(Cloud<float>{}, 0.1f);
    disc_query(empty, Cloud<float>{}, 0.1f, Point3<float>(0, 0, 0));
  }
  CHECK_THROWS_AS(DiscGrid<float>(Cloud<float>{{0, 0, 0}}, 0.0f), InvalidArgument);
  CHECK_THROWS_AS(DiscGrid<float>(Cloud<float>{{std::numeric_limits<float>::quiet_NaN(), 0, 0}}, 0.1f),
                  InvalidArgument);
}
