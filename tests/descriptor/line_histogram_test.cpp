// LineHistogram on hand-built clouds whose bins and N, W, P, rho are known exactly; edges, degenerate and bad input.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "descriptor/descriptor_fixtures.hpp"
#include "feeler/descriptor.hpp"

using feeler::BoundingBoxWindow;
using feeler::FixedWindow;
using feeler::LineHistogram;
using feeler::desc_test::Pts;

namespace {

/// A table seen from the front on the paper's 16 x 14 grid, bounding box x [0, 16], y [0, 14] (1 m bins):
/// a top slab of 17 points at x = 0..16, y = 0 (x = 16 sits on the max edge: last column), and two legs,
/// one point per line at x = 0.5 and 15.5 for lines 1..13 (line 13 at y = 14, the max edge: last line).
template <class S>
Pts<S> table(double dx = 0, double dy = 0, double dz = 0) {
  Pts<S> pts;
  for (int c = 0; c <= 16; ++c) pts.push_back(Eigen::Vector3d(c + dx, 0 + dy, 3 + dz).cast<S>());
  for (int l = 1; l <= 13; ++l) {
    const double y = l == 13 ? 14.0 : l + 0.5;
    pts.push_back(Eigen::Vector3d(0.5 + dx, y + dy, 2 + dz).cast<S>());
    pts.push_back(Eigen::Vector3d(15.5 + dx, y + dy, 4 + dz).cast<S>());
  }
  return pts;
}

}  // namespace

TEST_CASE_TEMPLATE("table on the paper grid: bins and descriptor by hand", S, float, double) {
  const auto r = LineHistogram<>().compute(table<S>());
  CHECK(r.counts.input == 17 + 26);
  CHECK(r.counts.used == 43);
  CHECK(r.counts.non_finite == 0);
  CHECK(r.counts.outside_window == 0);
  CHECK(r.window.x_min_m == 0);
  CHECK(r.window.x_max_m == 16);
  CHECK(r.window.y_min_m == 0);
  CHECK(r.window.y_max_m == 14);
  const auto g = r.grid();
  CHECK(g.columns() == 16);
  CHECK(g.lines() == 14);
  for (std::size_t c = 0; c < 15; ++c) CHECK(g.at(c, 0) == 1);
  CHECK(g.at(15, 0) == 2);  // x = 15 and x = 16 (max edge, clamped)
  for (std::size_t l = 1; l < 14; ++l) {
    CHECK(g.at(0, l) == 1);
    CHECK(g.at(15, l) == 1);
    for (std::size_t c = 1; c < 15; ++c) CHECK(g.at(c, l) == 0);
  }
  CHECK(g.total() == 43);

  // Top line: one cluster of 16 bins with all 17 points; densest line = 17 points. ceil(16/2) = 8.
  // Leg lines: two one-bin clusters of one point each, 2 points in the line.
  const auto v = r.view();
  CHECK(r.values().size() == 56);
  CHECK(v.clusters(0) == 1.f / 8);
  CHECK(v.widest_cluster(0) == 1.f);
  CHECK(v.cluster_points(0) == 1.f);
  CHECK(v.density(0) == 1.f);
  for (std::size_t l = 1; l < 14; ++l) {
    CHECK(v.clusters(l) == 2.f / 8);
    CHECK(v.widest_cluster(l) == 1.f / 16);
    CHECK(v.cluster_points(l) == static_cast<float>(1.0 / 17));
    CHECK(v.density(l) == static_cast<float>(2.0 / 17));
  }
  // Metric-major contract: N block, then W, P, rho; line 0 first.
  CHECK(r.descriptor[0] == 1.f / 8);
  CHECK(r.descriptor[14] == 1.f);
  CHECK(r.descriptor[14 + 1] == 1.f / 16);
  CHECK(r.descriptor[42 + 13] == static_cast<float>(2.0 / 17));
}

TEST_CASE("fixed window: hand grid of 8 x 2 with 1 m bins") {
  // Line 0 gets counts {2,1,0,0,3,0,1,1}, line 1 gets {0,0,0,0,0,0,0,5}.
  Pts<float> pts;
  auto put = [&](double x, double y, int count) {
    for (int i = 0; i < count; ++i) pts.push_back(Eigen::Vector3d(x, y, 1.0 + i).cast<float>());
  };
  put(0.5, 0.5, 2), put(1.5, 0.5, 1), put(4.5, 0.5, 3), put(6.5, 0.5, 1), put(7.5, 0.5, 1), put(7.5, 1.5, 5);
  const LineHistogram<8, 2, FixedWindow> h({.window = {.x_min_m = 0, .x_max_m = 8, .y_min_m = 0, .y_max_m = 2}});
  const auto r = h.compute(pts);
  CHECK(r.counts.used == 13);
  const std::array<float, 8> expected{3.f / 4, 1.f / 4, 2.f / 8, 1.f / 8, 3.f / 8, 5.f / 8, 1.f, 5.f / 8};
  for (std::size_t i = 0; i < 8; ++i) CHECK(r.descriptor[i] == expected[i]);
}

TEST_CASE("fixed window clips outside points, counts them, and clamps the max edges into the last bin") {
  const LineHistogram<8, 2, FixedWindow> h({.window = {.x_min_m = 0, .x_max_m = 8, .y_min_m = 0, .y_max_m = 2}});
  const Pts<double> pts{{0, 0, 1},    // min corner: bin (0, 0)
                        {8, 2, 1},    // max corner: bin (7, 1)
                        {8, 0.5, 1},  // x max edge: bin (7, 0)
                        {3.9, 2, 1},  // y max edge: bin (3, 1)
                        {8.001, 1, 1}, {-0.001, 1, 1}, {4, 2.001, 1}, {4, -0.001, 1}};
  const auto r = h.compute(pts);
  CHECK(r.counts.input == 8);
  CHECK(r.counts.used == 4);
  CHECK(r.counts.outside_window == 4);
  CHECK(r.grid().at(0, 0) == 1);
  CHECK(r.grid().at(7, 1) == 1);
  CHECK(r.grid().at(7, 0) == 1);
  CHECK(r.grid().at(3, 1) == 1);
  CHECK(r.grid().total() == 4);
  CHECK(r.window.x_max_m == 8);
}

TEST_CASE("fixed window with every point outside: all-zero descriptor, all points counted as clipped") {
  const Pts<float> pts{{5, 5, 1}, {-5, 0, 1}};
  const auto r = LineHistogram<16, 14, FixedWindow>().compute(pts);
  CHECK(r.counts.outside_window == 2);
  CHECK(r.counts.used == 0);
  for (float v : r.values()) CHECK(v == 0.f);
}

TEST_CASE("fixed window: absolute size matters, bounding box: it does not") {
  // A 0.5 m x 0.5 m square patch and the same patch scaled by 2 (exact in float).
  Pts<float> small, big;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) {
      const Eigen::Vector3f p(i / 32.f, j / 32.f, 1.f);
      small.push_back(p);
      big.push_back(Eigen::Vector3f(2 * p.x(), 2 * p.y(), 1.f));
    }
  const LineHistogram<16, 14, FixedWindow> fixed;
  CHECK(fixed.compute(small).descriptor != fixed.compute(big).descriptor);
  CHECK(fixed.compute(small).view().widest_cluster(7) < fixed.compute(big).view().widest_cluster(7));
  const LineHistogram<> bbox;
  CHECK(bbox.compute(small).descriptor == bbox.compute(big).descriptor);
}

TEST_CASE_TEMPLATE("empty input: all zeros, counts zero", S, float, double) {
  const auto r = LineHistogram<>().compute(Pts<S>{});
  CHECK(r.counts.input == 0);
  CHECK(r.counts.used == 0);
  CHECK(r.grid().total() == 0);
  for (float v : r.values()) CHECK(v == 0.f);
  CHECK(r.window.x_min_m == 0);
  CHECK(r.window.x_max_m == 0);
}

TEST_CASE_TEMPLATE("one point: one occupied bin in the top-left corner", S, float, double) {
  const auto r = LineHistogram<>().compute(Pts<S>{{S(0.3), S(-0.2), S(1.5)}});
  CHECK(r.counts.used == 1);
  CHECK(r.grid().at(0, 0) == 1);
  CHECK(r.grid().total() == 1);
  const auto v = r.view();
  CHECK(v.clusters(0) == 1.f / 8);
  CHECK(v.widest_cluster(0) == 1.f / 16);
  CHECK(v.cluster_points(0) == 1.f);
  CHECK(v.density(0) == 1.f);
  for (std::size_t l = 1; l < 14; ++l) {
    CHECK(v.clusters(l) == 0.f);
    CHECK(v.density(l) == 0.f);
  }
  CHECK(r.window.x_min_m == r.window.x_max_m);
}

TEST_CASE_TEMPLATE("all non-finite input: all zeros, every point counted as non-finite", S, float, double) {
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  const Pts<S> pts{{nan, 0, 1}, {0, nan, 1}, {0, 0, nan}, {inf, 0, 1}, {0, -inf, 1}, {0, 0, inf}};
  const auto r = LineHistogram<>().compute(pts);
  CHECK(r.counts.non_finite == 6);
  CHECK(r.counts.used == 0);
  for (float v : r.values()) CHECK(v == 0.f);
  const auto f = LineHistogram<16, 14, FixedWindow>().compute(pts);
  CHECK(f.counts.non_finite == 6);
  CHECK(f.counts.outside_window == 0);
}

TEST_CASE("non-finite points are skipped: same descriptor as the finite points alone") {
  const auto finite = table<float>();
  auto mixed = finite;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  // A NaN far outside the table's box would widen it if it were not skipped; so would an Inf.
  mixed.insert(mixed.begin() + 3, Eigen::Vector3f(100, nan, 1));
  mixed.insert(mixed.begin() + 10, Eigen::Vector3f(-100, 50, inf));
  mixed.push_back(Eigen::Vector3f(inf, inf, inf));
  const auto a = LineHistogram<>().compute(finite);
  const auto b = LineHistogram<>().compute(mixed);
  CHECK(b.counts.non_finite == 3);
  CHECK(b.counts.used == a.counts.used);
  CHECK(a.descriptor == b.descriptor);
  CHECK(a.bins == b.bins);
}

TEST_CASE("degenerate boxes: a vertical pole (zero width) and a horizontal wire (zero height)") {
  Pts<float> pole, wire;
  for (int i = 0; i <= 28; ++i) {
    pole.push_back(Eigen::Vector3f(0.25f, i / 16.f, 1.f));  // x constant: every point in column 0
    wire.push_back(Eigen::Vector3f(i / 16.f, 0.75f, 1.f));  // y constant: every point in line 0
  }
  const auto p = LineHistogram<>().compute(pole);
  CHECK(p.counts.used == 29);
  for (std::size_t l = 0; l < 14; ++l) {
    CHECK(p.grid().at(0, l) > 0);
    CHECK(p.view().clusters(l) == 1.f / 8);
    CHECK(p.view().widest_cluster(l) == 1.f / 16);
  }
  // Height 28/16 m in 14 lines of 2/16 m: two points per line, the max-edge point joins the last line.
  for (std::size_t l = 0; l < 13; ++l) CHECK(p.grid().at(0, l) == 2);
  CHECK(p.grid().at(0, 13) == 3);
  const auto w = LineHistogram<>().compute(wire);
  CHECK(w.grid().line(0).size() == 16);
  for (std::size_t c = 0; c < 16; ++c) CHECK(w.grid().at(c, 0) > 0);
  CHECK(w.view().widest_cluster(0) == 1.f);
  for (std::size_t l = 1; l < 14; ++l) CHECK(w.view().density(l) == 0.f);
  for (float v : w.values()) CHECK(std::isfinite(v));
}

TEST_CASE("vanishing and huge extents stay defined") {
  // Width 1e-320 (subnormal): 16 / width overflows, so treated as zero width: all in column 0.
  const Pts<double> tiny{{0, 0, 1}, {1e-320, 1, 1}};
  const auto t = LineHistogram<>().compute(tiny);
  CHECK(t.counts.used == 2);
  CHECK(t.grid().at(0, 0) == 1);
  CHECK(t.grid().at(0, 13) == 1);
  // max - min overflows double; half coordinates do not.
  const double big = std::numeric_limits<double>::max();
  const Pts<double> huge{{-big, 0, 1}, {big, 0, 1}, {0, 0, 1}};
  const auto h = LineHistogram<>().compute(huge);
  CHECK(h.grid().at(0, 0) == 1);
  CHECK(h.grid().at(8, 0) == 1);
  CHECK(h.grid().at(15, 0) == 1);
  const float fbig = std::numeric_limits<float>::max();
  const auto hf = LineHistogram<>().compute(Pts<float>{{-fbig, -fbig, 1}, {fbig, fbig, 1}});
  CHECK(hf.grid().at(0, 0) == 1);
  CHECK(hf.grid().at(15, 13) == 1);
}

TEST_CASE("bad settings throw a message naming the field") {
  using Fixed = LineHistogram<16, 14, FixedWindow>;
  CHECK_THROWS_WITH_AS(Fixed({.window = {.x_min_m = 1, .x_max_m = 1}}), doctest::Contains("x_min_m"),
                       feeler::InvalidArgument);
  CHECK_THROWS_WITH_AS(Fixed({.window = {.y_min_m = 0.5, .y_max_m = -0.5}}), doctest::Contains("y_min_m"),
                       feeler::InvalidArgument);
  CHECK_THROWS_AS(Fixed({.window = {.x_max_m = std::numeric_limits<double>::quiet_NaN()}}), feeler::InvalidArgument);
  CHECK_THROWS_AS(Fixed({.window = {.y_min_m = -std::numeric_limits<double>::infinity()}}), feeler::InvalidArgument);
  using Dyn = feeler::DynamicLineHistogram<>;
  CHECK_THROWS_WITH_AS(Dyn({.columns = 0}), doctest::Contains("columns"), feeler::InvalidArgument);
  CHECK_THROWS_WITH_AS(Dyn({.lines = 0}), doctest::Contains("lines"), feeler::InvalidArgument);
  CHECK_THROWS_WITH_AS(Dyn({.columns = 5000}), doctest::Contains("columns"), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::DynamicLineHistogram<FixedWindow>({.window = {.x_min_m = 2}}), feeler::InvalidArgument);
  CHECK_NOTHROW(Dyn({.columns = 1, .lines = 1}));
}
