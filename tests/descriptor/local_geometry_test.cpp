// The local-geometry descriptor: per-point eigenvalue features against a brute-force oracle and analytic
// shapes, its sparse bin, extent, depth spread and invariances.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <feeler/core/random.hpp>
#include <feeler/descriptor/concatenation.hpp>
#include <feeler/descriptor/line_histogram.hpp>
#include <feeler/descriptor/local_geometry.hpp>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>
#include "support/draws.hpp"

using namespace feeler;

namespace {

// The oracle: every neighbour by a full scan, the covariance in two passes, Eigen's iterative solver.
LocalShape oracle(const Cloud<double>& pts, std::size_t i, double r, std::size_t min_neighbors) {
  std::vector<Eigen::Vector3d> nb;
  for (const auto& p : pts)
    if ((p - pts[i]).squaredNorm() < r * r) nb.push_back(p);
  LocalShape s;
  s.neighbors = static_cast<std::uint32_t>(nb.size());
  if (nb.size() < min_neighbors) return s;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : nb) mean += p;
  mean /= static_cast<double>(nb.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : nb) cov += (p - mean) * (p - mean).transpose();
  cov /= static_cast<double>(nb.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d l = eig.eigenvalues();
  s.valid = true;
  s.linearity = static_cast<float>((l(2) - l(1)) / l(2));
  s.surfaceness = static_cast<float>((l(1) - l(0)) / l(2));
  s.scatter = static_cast<float>(l(0) / l(2));
  s.normal_verticality = static_cast<float>(std::abs(eig.eigenvectors().col(0).y()));
  s.principal_verticality = static_cast<float>(std::abs(eig.eigenvectors().col(2).y()));
  return s;
}

Cloud<double> line(SplitMix64& g, std::size_t n) {  // along (1, -2, 0.5), 1 mm of jitter across
  const Eigen::Vector3d dir = Eigen::Vector3d(1, -2, 0.5).normalized();
  Cloud<double> c;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d jitter = test::normal3(g);
    const double along = g.uniform(-0.5, 0.5);
    c.push_back(Eigen::Vector3d(0, -0.5, 2) + along * dir + 0.001 * jitter);
  }
  return c;
}

// A level 1 m x 1 m plane tilted about x: a 2 cm grid with 2 mm of jitter along it and 0.5 mm across it.
Cloud<double> plane(SplitMix64& g, double tilt_rad) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Cloud<double> c;
  for (int i = 0; i <= 50; ++i)
    for (int j = 0; j <= 50; ++j) {
      const Eigen::Vector3d n = test::normal3(g);
      c.push_back(Eigen::Vector3d(0, -0.5, 2) + R * Eigen::Vector3d(-0.5 + 0.02 * i + 0.002 * n.x(), 0.0005 * n.y(),
                                                                    -0.5 + 0.02 * j + 0.002 * n.z()));
    }
  return c;
}
// Within 0.3 m of the fixtures' centre (so a neighbourhood is a whole disc or ball, not cut by an edge).
bool interior(const Eigen::Vector3d& p) { return (p - Eigen::Vector3d(0, -0.5, 2)).norm() < 0.3; }

Cloud<double> blob(SplitMix64& g, std::size_t n) {  // uniform in a ball
  Cloud<double> c;
  while (c.size() < n) {
    const Eigen::Vector3d p = test::uniform3(g, -1, 1);
    if (p.norm() <= 1) c.push_back(Eigen::Vector3d(0, -0.5, 2) + 0.6 * p);
  }
  return c;
}

template <class F>
void check_fixture(const Cloud<double>& c, double r, F&& expect, bool whole_discs_only = false) {
  const auto shapes = local_shapes(c, r, 5);
  REQUIRE(shapes.size() == c.size());
  for (std::size_t i = 0; i < c.size(); i += 7) {
    if (whole_discs_only && !interior(c[i])) continue;
    const LocalShape ref = oracle(c, i, r, 5);
    REQUIRE(shapes[i].neighbors == ref.neighbors);
    REQUIRE(shapes[i].valid == ref.valid);
    if (!ref.valid) continue;
    CHECK(shapes[i].linearity == doctest::Approx(ref.linearity).epsilon(1e-4));
    CHECK(shapes[i].surfaceness == doctest::Approx(ref.surfaceness).epsilon(1e-4));
    CHECK(shapes[i].scatter == doctest::Approx(ref.scatter).epsilon(1e-4).scale(1e-6));
    CHECK(shapes[i].normal_verticality == doctest::Approx(ref.normal_verticality).epsilon(1e-4));
    CHECK(shapes[i].principal_verticality == doctest::Approx(ref.principal_verticality).epsilon(1e-4));
    expect(shapes[i]);
  }
}

}  // namespace

TEST_CASE("per-point features match the brute-force oracle, and the analytic shapes") {
  SplitMix64 g(1);
  SUBCASE("a line: linearity near 1, its direction's verticality 2 / sqrt(5.25)") {
    check_fixture(line(g, 400), 0.1, [](const LocalShape& s) {
      CHECK(s.linearity > 0.97);
      CHECK(s.principal_verticality == doctest::Approx(2 / std::sqrt(5.25)).epsilon(0.01));
    });
  }
  SUBCASE("a plane: surfaceness near 1") {
    check_fixture(
        plane(g, 0), 0.15,
        [](const LocalShape& s) {
          CHECK(s.surfaceness > 0.85);
          CHECK(s.scatter < 0.01);
          CHECK(s.normal_verticality == doctest::Approx(1.0).epsilon(1e-3));
        },
        true);
  }
  SUBCASE("an isotropic blob: scatter near 1") {
    check_fixture(
        blob(g, 8000), 0.2, [](const LocalShape& s) { CHECK(s.scatter > 0.6); }, true);
  }
  for (double t : {0.3, 0.7, 1.2}) {
    CAPTURE(t);
    check_fixture(
        plane(g, t), 0.15,
        [t](const LocalShape& s) {
          // 0.5 mm of noise on a 15 cm disc tilts the fitted normal by a fraction of a degree.
          CHECK(std::abs(s.normal_verticality - std::cos(t)) < 0.005);
        },
        true);
  }
}

TEST_CASE("too few neighbours are counted in their own bin, never dropped") {
  // Points 1 m apart: every neighbourhood holds only its point.
  Cloud<float> sparse;
  for (int i = 0; i < 30; ++i) sparse.push_back(Point3<float>(0.05f * (i % 5), -0.05f * (i / 5), 2.0f + 0.001f * i));
  LocalGeometry lg({.radii_m = {0.01f, 0.02f}});
  const auto r = lg.compute(sparse);
  const DescriptorLayout& l = lg.layout();
  REQUIRE(r.queries.size() == 2);
  CHECK(r.sparse[0] == r.queries[0]);
  CHECK(r.values[l.blocks[*l.find("r1.sparse")].offset] == 1.0f);
  for (const char* f : {"r1.linearity", "r1.surfaceness", "r1.scatter"}) {
    const DescriptorBlock& b = l.blocks[*l.find(f)];
    for (std::size_t i = 0; i < b.size; ++i) CHECK(r.values[b.offset + i] == 0.0f);
  }
  // Dense enough: nothing sparse, every histogram sums to 1.
  SplitMix64 g(2);
  const Cloud<double> dense = plane(g, 0.2);
  const LocalGeometry defaults;
  const auto d = defaults.compute(dense);
  CHECK(d.sparse[0] == 0);
  const DescriptorLayout& dl = defaults.layout();
  const DescriptorBlock& h = dl.blocks[*dl.find("r1.surfaceness")];
  double sum = 0;
  for (std::size_t i = 0; i < h.size; ++i) sum += d.values[h.offset + i];
  CHECK(sum == doctest::Approx(1.0));
}

TEST_CASE("extent, height and depth spread of known shapes") {
  const LocalGeometry lg;
  const DescriptorLayout& l = lg.layout();
  const auto block = [&](const std::vector<float>& v, const char* name) {
    const DescriptorBlock& b = l.blocks[*l.find(name)];
    return std::vector<float>(v.begin() + static_cast<std::ptrdiff_t>(b.offset),
                              v.begin() + static_cast<std::ptrdiff_t>(b.offset + b.size));
  };
  // A flat wall 1 m wide and 0.6 m tall, 3 m ahead, seen straight on: a 1 cm grid of points.
  Cloud<float> wall;
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 60; ++j) wall.push_back(Point3<float>(-0.5f + 0.01f * i, -0.01f * j, 3.0f));
  const auto w = lg.compute(wall).values;
  const auto extent = block(w, "extent");
  CHECK(extent[0] == doctest::Approx(1.0).epsilon(1e-5));  // across the view
  CHECK(extent[1] == doctest::Approx(0.0).scale(1));       // along it: a plane
  CHECK(extent[2] == doctest::Approx(0.6).epsilon(1e-5));  // height
  const auto flat = block(w, "depth_spread");
  CHECK(flat[0] < 1e-4f);
  CHECK(flat[2] == 0.0f);  // nothing rough
  // The same wall with every other column pushed 20 cm back (foliage lets the sensor see behind its front).
  Cloud<float> porous = wall;
  for (auto& p : porous)
    if (static_cast<int>(std::lround((p.x() + 0.5f) / 0.01f)) % 8 < 3) p.z() += 0.2f;
  const auto rough = block(lg.compute(porous).values, "depth_spread");
  CHECK(rough[0] > 0.04f);
  CHECK(rough[2] > 0.5f);
  // Above the window (1 m) nothing counts: a taller wall has the same height value.
  Cloud<float> tall = wall;
  for (int i = 0; i <= 100; ++i)
    for (int j = 61; j <= 200; ++j) tall.push_back(Point3<float>(-0.5f + 0.01f * i, -0.01f * j, 3.0f));
  CHECK(block(lg.compute(tall).values, "extent")[2] == doctest::Approx(1.0).epsilon(1e-5));
  // The height profile: the 0.6 m wall over bands 0-0.1, 0.1-0.25, 0.25-0.5, 0.5-1, 1+.
  const auto profile = block(w, "height_profile");
  CHECK(profile[3] > 0.1f);
  CHECK(profile[4] == 0.0f);
}

TEST_CASE("the window keeps the points within its half-width of the median across position, on many points") {
  // 12,000 points on a wall 4 m wide, three quarters of them on its left half, rising to the right: the median
  // is off the wall's centre and the view is turned towards the left, so which points the window keeps shows in
  // the extent across and in height. The expectation: the window recomputed here with a full std::nth_element.
  const LocalGeometry lg;
  const DescriptorLayout& l = lg.layout();
  Cloud<float> wall;
  for (int i = 0; i < 9000; ++i) wall.emplace_back(-2.0f + 2.0f * static_cast<float>(i) / 9000.0f, 0.0f, 3.0f);
  for (int i = 0; i < 3000; ++i) wall.emplace_back(2.0f * static_cast<float>(i) / 3000.0f, 0.0f, 3.0f);
  for (auto& p : wall) p.y() = -(0.2f + 0.1f * (p.x() + 2.0f));
  const auto across_of = [](const Cloud<float>& c) {
    double x = 0, z = 0;
    for (const auto& p : c) x += p.x(), z += p.z();
    const double n = std::hypot(x, z), dx = x / n, dz = z / n;
    std::vector<double> a;
    for (const auto& p : c) a.push_back(dz * p.x() - dx * p.z());
    return a;
  };
  std::vector<double> across = across_of(wall), sorted = across;
  const auto mid = static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), sorted.begin() + mid, sorted.end());
  Cloud<float> kept;
  for (std::size_t i = 0; i < wall.size(); ++i)
    if (std::abs(across[i] - sorted[static_cast<std::size_t>(mid)]) <= 0.75) kept.push_back(wall[i]);
  REQUIRE(kept.size() > 3000);
  REQUIRE(kept.size() < 9000);
  const std::vector<double> kept_across = across_of(kept);  // the extent is measured in the kept points' view
  const auto [lo, hi] = std::minmax_element(kept_across.begin(), kept_across.end());
  double top = 0;
  for (const auto& p : kept) top = std::max(top, -static_cast<double>(p.y()));
  const auto v = lg.compute(wall).values;
  const std::size_t extent = l.blocks[*l.find("extent")].offset;
  CHECK(v[extent] == doctest::Approx(*hi - *lo).epsilon(1e-6));
  CHECK(v[extent + 2] == doctest::Approx(top).epsilon(1e-6));
}

TEST_CASE("porosity, facing and thickness of known shapes") {
  const LocalGeometry lg;
  const DescriptorLayout& l = lg.layout();
  const auto block = [&](const std::vector<float>& v, const char* name) {
    const DescriptorBlock& b = l.blocks[*l.find(name)];
    return std::vector<float>(v.begin() + static_cast<std::ptrdiff_t>(b.offset),
                              v.begin() + static_cast<std::ptrdiff_t>(b.offset + b.size));
  };
  // A wall 1 m wide and 0.6 m tall, 3 m straight ahead, leaning back by `lean` (its top farther): a 1 cm grid.
  const auto wall = [](double lean) {
    Cloud<float> c;
    for (int i = 0; i <= 100; ++i)
      for (int j = 0; j <= 60; ++j)
        c.push_back(Point3<float>(-0.5f + 0.01f * i, -0.01f * j, static_cast<float>(3.0 + 0.01 * j * std::tan(lean))));
    return c;
  };
  const auto upright = lg.compute(wall(0)).values;
  for (const char* name : {"front_roughness", "front_step", "front_step_share", "facing", "thickness"})
    for (float v : block(upright, name)) CHECK(v == doctest::Approx(0.0).scale(1e-5));
  // Leaning back by 30 degrees: the normal's verticality is sin 30; the tilt is atan of the ridge-shrunk depth
  // slope, tan 30 x var / (var + 0.02^2) with var the variance of 61 heights 1 cm apart (on every point, not on
  // voxel centroids, so the heights are exactly those); still one layer.
  const double lean = std::numbers::pi / 6, var = 0.01 * 0.01 * (61.0 * 61.0 - 1) / 12;
  const auto leaning = LocalGeometry({.porosity_leaf_fraction = 0}).compute(wall(lean)).values;
  const auto facing = block(leaning, "facing");
  CHECK(facing[0] == doctest::Approx(0.5).epsilon(1e-4));
  CHECK(facing[1] ==
        doctest::Approx(std::atan(std::tan(lean) * var / (var + 4e-4)) / (0.5 * std::numbers::pi)).epsilon(1e-4));
  // The plane's residual is the ridge's shrinkage times the height's offset: at most 1.3% of 0.35 m.
  CHECK(block(leaning, "thickness")[1] < 0.005f);
  CHECK(block(leaning, "front_roughness")[1] < 0.005f);  // the same shrinkage within each disc: millimetres
  // The upright wall with 3 of every 8 columns 20 cm back: every neighbourhood's depths are two layers in
  // proportion 3 : 5, whose rms about their mean is 0.2 sqrt(3/8 x 5/8) = 0.097 m.
  Cloud<float> porous = wall(0);
  for (auto& p : porous)
    if (static_cast<int>(std::lround((p.x() + 0.5f) / 0.01f)) % 8 < 3) p.z() += 0.2f;
  const auto holes = lg.compute(porous).values;
  CHECK(block(holes, "front_roughness")[0] == doctest::Approx(0.2 * std::sqrt(15.0 / 64)).epsilon(0.15));
  CHECK(block(holes, "front_roughness")[1] == doctest::Approx(0.2 * std::sqrt(15.0 / 64)).epsilon(0.15));
  CHECK(block(holes, "front_step_share")[0] > 0.1f);
  CHECK(block(holes, "front_step")[1] == doctest::Approx(0.2).epsilon(0.05));  // the 90th percentile: a layer apart
  CHECK(block(holes, "thickness")[1] == doctest::Approx(0.2 * 5 / 8).epsilon(0.15));  // a back point off the mean
}

TEST_CASE("turning the scene about the sensor's vertical changes nothing; no points gives zeros") {
  SplitMix64 g(3);
  Cloud<double> shrub;
  for (int i = 0; i < 2000; ++i) {
    const double z = 1.5 + g.uniform(0, 0.3), y = -g.uniform(0, 0.5), x = g.uniform(-0.3, 0.3);
    shrub.push_back(Eigen::Vector3d(x, y, z));
  }
  const LocalGeometry lg;
  const auto a = lg.compute(shrub).values;
  Cloud<double> turned;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (const auto& p : shrub) turned.push_back(R * p);
  const auto b = lg.compute(turned).values;
  REQUIRE(a.size() == b.size());
  // Voxel boundaries move with the turn, so histograms shift a little; extents and ratios hold.
  double diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff += std::abs(a[i] - b[i]);
  CHECK(diff / static_cast<double>(a.size()) < 0.05);
  const DescriptorLayout& l = lg.layout();
  const std::size_t e = l.blocks[*l.find("extent")].offset;
  CHECK(b[e + 2] == doctest::Approx(a[e + 2]).epsilon(1e-5));  // height does not turn

  CHECK(lg.compute(Cloud<float>{}).values == std::vector<float>(l.dimension, 0.0f));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Cloud<float> with_nan(10, Point3<float>(nan, 0, 1));
  with_nan.push_back(Point3<float>(0, -0.2f, 1));
  const auto one = lg.compute(with_nan);
  CHECK(one.points == 1);
  for (float v : one.values) CHECK(std::isfinite(v));
}

TEST_CASE("the points' order changes nothing") {
  // The descriptor orders the points cell by cell itself (cloud/cell_order.hpp), and its sums run in the voxels'
  // and neighbours' order: a shuffled or reversed cloud moves them by roundings, which on this cloud leave every
  // bin and count as it was and every value within 1e-6.
  SplitMix64 g(4);
  Cloud<float> shrub;
  for (int i = 0; i < 20000; ++i) {
    const float z = 1.5f + 0.4f * g.uniformf(), y = -0.6f * g.uniformf(), x = -0.4f + 0.8f * g.uniformf();
    shrub.push_back({x, y, z});
  }
  const LocalGeometry lg;
  const auto a = lg.compute(shrub);
  for (std::size_t i = shrub.size() - 1; i > 0; --i) std::swap(shrub[i], shrub[g.below(i + 1)]);  // Fisher-Yates
  const auto shuffled = lg.compute(shrub);
  std::reverse(shrub.begin(), shrub.end());
  const auto reversed = lg.compute(shrub);
  REQUIRE(a.values.size() == shuffled.values.size());
  for (const auto* b : {&shuffled, &reversed}) {
    CHECK(b->queries == a.queries);
    CHECK(b->sparse == a.sparse);
    for (std::size_t i = 0; i < a.values.size(); ++i)
      CHECK(b->values[i] == doctest::Approx(a.values[i]).epsilon(1e-6).scale(1e-9));
  }
}

TEST_CASE("the exact computation and the downsampled one agree on simple shapes") {
  SplitMix64 g(4);
  const Cloud<double> p = plane(g, 0.0);
  LocalGeometry::Settings exact;
  exact.leaf_fraction = 0;
  const LocalGeometry downsampled, every_point(exact);
  const auto fast = downsampled.compute(p).values, slow = every_point.compute(p).values;
  const DescriptorLayout& l = downsampled.layout();
  for (const char* name : {"r1.normal_verticality", "r2.normal_verticality"}) {
    const DescriptorBlock& b = l.blocks[*l.find(name)];
    CHECK(fast[b.offset + b.size - 1] == doctest::Approx(1.0));  // every neighbourhood level
    CHECK(slow[b.offset + b.size - 1] == doctest::Approx(1.0));
  }
}

TEST_CASE("leaves so small that every voxel key overflows give zeros, never a NaN or an empty read") {
  // The settings take any leaf > 0; at 1e-12 m every voxel of a metre-scale object lies beyond 32-bit keys, so
  // the queries, the roughness's and the front view's voxels are all empty. (The height profile's leaf is at
  // least a third of the smallest radius: it still counts voxels.)
  LocalGeometry::Settings tiny;
  tiny.leaf_fraction = 1e-12f;
  tiny.porosity_leaf_fraction = 1e-12f;
  tiny.roughness_leaf_m = 1e-12f;
  const LocalGeometry d(tiny);
  SplitMix64 g(3);
  const LocalGeometry::Result r = d.compute(blob(g, 300));
  CHECK(r.points == 300);
  REQUIRE(r.queries.size() == tiny.radii_m.size());
  for (std::size_t q : r.queries) CHECK(q == 0);
  for (float v : r.values) CHECK(std::isfinite(v));
  const DescriptorLayout& l = d.layout();
  for (const auto& b : l.blocks)
    if (b.name != "extent" && b.name != "shape_ratios" && b.name != "height_profile" && b.name != "facing")
      for (std::size_t i = b.offset; i < b.offset + b.size; ++i) CHECK_MESSAGE(r.values[i] == 0.0f, b.name);
}

TEST_CASE("the local-geometry layout names its blocks and settings") {
  const LocalGeometry lg;
  const DescriptorLayout& l = lg.layout();
  CHECK(l.name == "local_geometry");
  CHECK(l.dimension == 2 * (5 * 4 + 1) + 3 + 2 + 5 + 3 + 2 + 2 + 1 + 2 + 2);
  CHECK(l.version.rfind("v2:", 0) == 0);
  l.validate("test");
  CHECK(LocalGeometry({.radii_m = {0.1f, 0.2f}}).layout().id() != l.id());
  CHECK_THROWS_AS(LocalGeometry({.radii_m = {}}), InvalidArgument);
  CHECK_THROWS_AS(LocalGeometry({.min_neighbors = 2}), InvalidArgument);
  CHECK_THROWS_AS(LocalGeometry({.height_bands_m = {0.5f, 0.1f}}), InvalidArgument);
  CHECK_THROWS_AS(LocalGeometry({.porosity_leaf_fraction = -0.01f}), InvalidArgument);
  CHECK_THROWS_AS(LocalGeometry({.porosity_leaf_fraction = 1.5f}), InvalidArgument);
  CHECK_THROWS_AS(LocalGeometry({.porosity_radius_m = 0}), InvalidArgument);
  CHECK_THROWS_AS(LocalGeometry({.porosity_step_m = std::numeric_limits<float>::quiet_NaN()}), InvalidArgument);
  CHECK_THROWS_AS(LocalGeometry({.porosity_step_m = -1}), InvalidArgument);
  CHECK_THROWS_AS(LocalGeometry({.plane_min_spread_m = -1}), InvalidArgument);
  LocalGeometry::Settings bad_weight;
  bad_weight.weights.porosity = -1;
  CHECK_THROWS_AS(LocalGeometry{bad_weight}, InvalidArgument);
  CHECK(LocalGeometry({.porosity_radius_m = 0.2f}).layout().id() != l.id());
  CHECK(LocalGeometry({.plane_min_spread_m = 0.01f}).layout().id() != l.id());
  static_assert(Descriptor<LocalGeometry>);
}

TEST_CASE("a concatenation writes its parts side by side; its blocks keep their names and shares") {
  const LineHistogram<> lh;
  const LocalGeometry lg;
  const Concatenation<LineHistogram<>, LocalGeometry> both({1.0f, 3.0f}, lh, lg);
  const DescriptorLayout& l = both.layout();
  CHECK(l.dimension == lh.layout().dimension + lg.layout().dimension);
  CHECK(l.name == "line_histogram+local_geometry");
  REQUIRE(l.find("line_histogram.N"));
  REQUIRE(l.find("local_geometry.extent"));
  double lh_share = 0, total = 0;
  for (const auto& b : l.blocks) total += b.weight, lh_share += b.name.rfind("line_histogram.", 0) == 0 ? b.weight : 0;
  CHECK(lh_share / total == doctest::Approx(0.25));
  SplitMix64 g(5);
  Cloud<float> c;
  for (int i = 0; i < 500; ++i) {
    const double y = -g.uniform(0, 0.5), x = g.uniform(-0.3, 0.3);
    c.push_back(Point3<float>(float(x), float(y), 1.0f));
  }
  const auto v = describe(both, c), a = describe(lh, c), b = describe(lg, c);
  CHECK(std::equal(a.begin(), a.end(), v.begin()));
  CHECK(std::equal(b.begin(), b.end(), v.begin() + static_cast<std::ptrdiff_t>(a.size())));
  static_assert(Descriptor<Concatenation<LineHistogram<>, LocalGeometry>>);
}
