// Descriptor properties on seeded random clouds: invariances, bounds, agreement between variants, scalars and
// cloud models, and agreement with a reference built from the paper's definitions.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "descriptor/descriptor_fixtures.hpp"
#include "feeler/cloud/strided_view.hpp"
#include "feeler/descriptor.hpp"

using feeler::BoundingBoxWindow;
using feeler::DynamicLineHistogram;
using feeler::FixedWindow;
using feeler::LineHistogram;
using namespace feeler::desc_test;

namespace {

constexpr std::array<Shape, 5> kShapes{Shape::box, Shape::two_blobs, Shape::bush, Shape::pole, Shape::sparse};
constexpr std::array<std::size_t, 5> kSizes{1, 2, 7, 300, 3000};

template <class R>
void check_bounds_and_structure(const R& r) {
  const auto v = r.view();
  const auto g = r.grid();
  const double max_clusters = static_cast<double>((g.columns() + 1) / 2);
  float max_density = 0;
  for (std::size_t l = 0; l < v.lines(); ++l) {
    for (float x : {v.clusters(l), v.widest_cluster(l), v.cluster_points(l), v.density(l)}) {
      REQUIRE(std::isfinite(x));
      CHECK(x >= 0.f);
      CHECK(x <= 1.f);
    }
    // N and W are whole numbers of clusters and bins before normalisation.
    const double n = v.clusters(l) * max_clusters, w = v.widest_cluster(l) * static_cast<double>(g.columns());
    CHECK(std::abs(n - std::round(n)) < 1e-5);
    CHECK(std::abs(w - std::round(w)) < 1e-4);
    CHECK(v.cluster_points(l) <= v.density(l));  // the main cluster is part of the line
    CHECK((v.widest_cluster(l) > 0.f) == (v.clusters(l) > 0.f));
    max_density = std::max(max_density, v.density(l));
  }
  CHECK(g.total() == r.counts.used);
  CHECK(r.counts.input == r.counts.used + r.counts.non_finite + r.counts.outside_window);
  CHECK(max_density == (r.counts.used > 0 ? 1.f : 0.f));  // the densest line is the reference
}

/// The descriptor from the definitions: reference bins (divide, floor, clamp) and '#'/'.' runs per line.
std::vector<float> reference_descriptor(const Pts<double>& pts, std::size_t columns, std::size_t lines) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& p : pts)
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  std::vector<std::vector<std::uint32_t>> rows(lines, std::vector<std::uint32_t>(columns, 0));
  for (const auto& p : pts) ++rows[ref_bin(p.y(), y0, y1, lines)][ref_bin(p.x(), x0, x1, columns)];
  std::vector<RefLine> ref;
  std::size_t densest = 0;
  for (const auto& row : rows) ref.push_back(ref_line(row)), densest = std::max(densest, ref.back().points);
  std::vector<float> out(4 * lines, 0.f);
  for (std::size_t l = 0; l < lines; ++l) {
    out[l] = static_cast<float>(double(ref[l].n) / double((columns + 1) / 2));
    out[lines + l] = static_cast<float>(double(ref[l].w) / double(columns));
    out[2 * lines + l] = densest ? static_cast<float>(double(ref[l].p) / double(densest)) : 0.f;
    out[3 * lines + l] = densest ? static_cast<float>(double(ref[l].points) / double(densest)) : 0.f;
  }
  return out;
}

}  // namespace

TEST_CASE("descriptor equals the reference built from the paper's definitions") {
  std::uint64_t seed = 1;
  for (Shape shape : kShapes)
    for (std::size_t n : kSizes)
      for (const auto& grid : {std::pair<std::size_t, std::size_t>{16, 14}, {5, 3}, {1, 1}, {33, 2}}) {
        const std::size_t columns = grid.first, lines = grid.second;  // not a structured binding: CAPTURE is a lambda
        const auto pts = object_cloud(seed++, n, shape);
        const DynamicLineHistogram<> h({.columns = columns, .lines = lines});
        const auto r = h.compute(pts);
        const auto ref = reference_descriptor(pts, columns, lines);
        CAPTURE(n);
        CAPTURE(columns);
        REQUIRE(r.descriptor.size() == ref.size());
        for (std::size_t i = 0; i < ref.size(); ++i) CHECK(r.descriptor[i] == ref[i]);
      }
}

TEST_CASE("normalisation bounds and structure on random clouds, both windows") {
  std::uint64_t seed = 100;
  for (Shape shape : kShapes)
    for (std::size_t n : kSizes) {
      auto pts = object_cloud(seed++, n, shape);
      if (n > 5) pts[n / 2].y() = std::nan("");  // one invalid pixel
      check_bounds_and_structure(LineHistogram<>().compute(pts));
      check_bounds_and_structure(LineHistogram<16, 14, FixedWindow>().compute(pts));
      check_bounds_and_structure(LineHistogram<7, 3>().compute(pts));
      check_bounds_and_structure(DynamicLineHistogram<FixedWindow>({.columns = 9, .lines = 20}).compute(pts));
    }
}

TEST_CASE("bounding-box descriptor is invariant to translation and to uniform scaling") {
  std::uint64_t seed = 200;
  for (Shape shape : kShapes) {
    const auto pts = object_cloud(seed++, 2000, shape);
    const auto base = LineHistogram<>().compute(pts);
    for (const Eigen::Vector3d& t : {Eigen::Vector3d(3.25, -1.5, 0.75), Eigen::Vector3d(-0.015625, 7, -1)}) {
      Pts<double> moved;
      for (const auto& p : pts) moved.push_back(p + t);  // lattice + lattice: exact
      const auto r = LineHistogram<>().compute(moved);
      CHECK(r.descriptor == base.descriptor);
      CHECK(r.bins == base.bins);
      CHECK(r.window.x_min_m == doctest::Approx(base.window.x_min_m + t.x()));
    }
    Pts<double> scaled;
    for (const auto& p : pts) scaled.push_back(4 * p);  // power of two: exact
    CHECK(LineHistogram<>().compute(scaled).descriptor == base.descriptor);
  }
}

TEST_CASE("descriptor is invariant to point order") {
  Rng rng{300};
  for (Shape shape : kShapes) {
    auto pts = object_cloud(rng.next(), 1500, shape);
    const auto base = LineHistogram<>().compute(pts);
    const auto base_fixed = LineHistogram<16, 14, FixedWindow>().compute(pts);
    for (std::size_t i = pts.size() - 1; i > 0; --i) std::swap(pts[i], pts[rng.below(i + 1)]);  // Fisher-Yates
    CHECK(LineHistogram<>().compute(pts).descriptor == base.descriptor);
    CHECK(LineHistogram<16, 14, FixedWindow>().compute(pts).descriptor == base_fixed.descriptor);
    std::reverse(pts.begin(), pts.end());
    CHECK(LineHistogram<>().compute(pts).bins == base.bins);
  }
}

TEST_CASE("float and double clouds of the same values give identical descriptors") {
  std::uint64_t seed = 400;
  for (Shape shape : kShapes)
    for (std::size_t n : kSizes) {
      const auto d = object_cloud(seed++, n, shape);
      const auto f = cast<float>(d);
      CHECK(LineHistogram<>().compute(f).descriptor == LineHistogram<>().compute(d).descriptor);
      CHECK(LineHistogram<>().compute(f).bins == LineHistogram<>().compute(d).bins);
      const LineHistogram<16, 14, FixedWindow> fixed({.window = {-0.5, 0.5, -0.25, 0.25}});
      CHECK(fixed.compute(f).descriptor == fixed.compute(d).descriptor);
      CHECK(fixed.compute(f).counts.outside_window == fixed.compute(d).counts.outside_window);
    }
}

TEST_CASE("compile-time and run-time grids agree exactly") {
  std::uint64_t seed = 500;
  for (Shape shape : kShapes) {
    const auto pts = cast<float>(object_cloud(seed++, 2500, shape));
    const auto a = LineHistogram<>().compute(pts);
    const auto b = DynamicLineHistogram<>().compute(pts);
    CHECK(std::equal(a.descriptor.begin(), a.descriptor.end(), b.descriptor.begin(), b.descriptor.end()));
    CHECK(std::equal(a.bins.begin(), a.bins.end(), b.bins.begin(), b.bins.end()));
    const auto c = LineHistogram<5, 3, FixedWindow>({.window = {-0.3, 0.3, -0.2, 0.4}}).compute(pts);
    const auto d =
        DynamicLineHistogram<FixedWindow>({.columns = 5, .lines = 3, .window = {-0.3, 0.3, -0.2, 0.4}}).compute(pts);
    CHECK(std::equal(c.descriptor.begin(), c.descriptor.end(), d.descriptor.begin(), d.descriptor.end()));
    CHECK(c.counts.outside_window == d.counts.outside_window);
    CHECK(c.counts.outside_window > 0);  // the window is smaller than most shapes: clipping is exercised
  }
}

TEST_CASE("dynamic compute into a reused result matches a fresh one") {
  const DynamicLineHistogram<> h({.columns = 12, .lines = 9});
  DynamicLineHistogram<>::Result reused;
  for (std::uint64_t seed = 600; seed < 605; ++seed) {
    const auto pts = object_cloud(seed, 800, Shape::bush);
    h.compute(pts, reused);
    const auto fresh = h.compute(pts);
    CHECK(reused.descriptor == fresh.descriptor);
    CHECK(reused.bins == fresh.bins);
    CHECK(reused.descriptor.size() == h.dimension());
  }
}

TEST_CASE("every built-in cloud model gives the same descriptor (pointer and traits paths)") {
  const auto ref = cast<float>(object_cloud(700, 1200, Shape::two_blobs));
  const auto expected = LineHistogram<>().compute(ref);
  Eigen::Matrix3Xf matrix(3, static_cast<Eigen::Index>(ref.size()));
  Eigen::Matrix<float, 3, Eigen::Dynamic, Eigen::RowMajor> row_major(3, static_cast<Eigen::Index>(ref.size()));
  std::vector<std::array<float, 3>> arrays;
  std::vector<float> padded;  // x, y, z, pad: a 16-byte stride like PCL's PointXYZ
  for (std::size_t i = 0; i < ref.size(); ++i) {
    matrix.col(static_cast<Eigen::Index>(i)) = ref[i];
    row_major.col(static_cast<Eigen::Index>(i)) = ref[i];
    arrays.push_back({ref[i].x(), ref[i].y(), ref[i].z()});
    padded.insert(padded.end(), {ref[i].x(), ref[i].y(), ref[i].z(), 1.f});
  }
  const feeler::StridedView<float> view(padded.data(), ref.size(), 4 * sizeof(float));
  CHECK(LineHistogram<>().compute(matrix).descriptor == expected.descriptor);
  CHECK(LineHistogram<>().compute(row_major).descriptor == expected.descriptor);
  CHECK(LineHistogram<>().compute(arrays).descriptor == expected.descriptor);
  CHECK(LineHistogram<>().compute(view).descriptor == expected.descriptor);
}
