// voxel_key, VoxelGrid and voxel_downsample against a std::map reference with 64-bit keys: seeded
// clouds, exact voxel boundaries, huge coordinates, degenerate clouds, order, reuse and validation.
#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include <doctest/doctest.h>

#include "feeler/cloud.hpp"
#include "support/cloud_fixtures.hpp"

namespace {

using feeler::test::Ref;

using feeler::test::P3;

/// The whole VoxelResult against the reference, voxel by voxel in first-occurrence order.
template <class S>
void check_against_reference(const feeler::VoxelResult<S>& got, const std::vector<feeler::VoxelKey>& keys,
                             const feeler::test::RefVoxels<S>& want, std::size_t input) {
  REQUIRE(got.centroids.size() == want.voxels.size());
  REQUIRE(got.points_per_voxel.size() == want.voxels.size());
  REQUIRE(keys.size() == want.voxels.size());
  std::size_t bad = 0;
  for (std::size_t v = 0; v < want.voxels.size(); ++v) {
    const auto& w = want.voxels[v];
    const bool ok = keys[v].x == w.x && keys[v].y == w.y && keys[v].z == w.z && got.points_per_voxel[v] == w.n &&
                    feeler::test::close(got.centroids[v], w.centroid);
    if (!ok && bad++ < 5) {
      CAPTURE(v);
      CAPTURE(w.x);
      CAPTURE(keys[v].x);
      CHECK(ok);
    }
  }
  CHECK(bad == 0);
  CHECK(got.counts.input == input);
  CHECK(got.counts.kept == want.kept);
  CHECK(got.counts.non_finite == want.non_finite);
  CHECK(got.out_of_range == want.out_of_range);
  CHECK(got.counts.input == got.counts.kept + got.counts.non_finite + got.counts.outside + got.out_of_range);
  std::size_t sum = 0;
  for (auto n : got.points_per_voxel) sum += n;
  CHECK(sum == got.counts.kept);
}

template <class S>
bool same_result(const feeler::VoxelResult<S>& a, const feeler::VoxelResult<S>& b) {
  return feeler::test::identical(a.centroids, b.centroids) && a.points_per_voxel == b.points_per_voxel &&
         a.counts.input == b.counts.input && a.counts.kept == b.counts.kept &&
         a.counts.non_finite == b.counts.non_finite && a.counts.outside == b.counts.outside &&
         a.out_of_range == b.out_of_range;
}

using feeler::test::everywhere;

}  // namespace

TEST_CASE_TEMPLATE("voxel_key is floor(x / leaf) per axis, exact on binary boundaries", S, float, double) {
  const S inv = 4;  // leaf 0.25
  using K = feeler::VoxelKey;
  CHECK(feeler::voxel_key(P3<S>(0, 0, 0), inv) == K{0, 0, 0});
  CHECK(feeler::voxel_key(P3<S>(S(0.25), S(-0.25), S(0.5)), inv) == K{1, -1, 2});
  CHECK(feeler::voxel_key(P3<S>(std::nextafter(S(0.25), S(0)), S(-1e-30), S(-0.0)), inv) == K{0, -1, 0});
  CHECK(feeler::voxel_key(P3<S>(S(-0.5), std::nextafter(S(-0.5), S(0)), S(-0.5000001)), inv) == K{-2, -2, -3});
  CHECK(feeler::voxel_key(P3<S>(S(1000.75), S(-1000.75), S(1e6)), inv) == K{4003, -4003, 4000000});
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  CHECK_FALSE(feeler::voxel_key(P3<S>(nan, 0, 0), inv));
  CHECK_FALSE(feeler::voxel_key(P3<S>(0, inf, 0), inv));
  CHECK_FALSE(feeler::voxel_key(P3<S>(0, 0, -inf), inv));
  // Indices beyond 32 bits are refused, never wrapped.
  CHECK_FALSE(feeler::voxel_key(P3<S>(S(1e9), 0, 0), inv));
  CHECK_FALSE(feeler::voxel_key(P3<S>(0, S(-1e9), 0), inv));
}

TEST_CASE("voxel keys at +-1e5 m with 1 mm leaves: exact, distinct, no overflow (double)") {
  // Voxel centres (k + 0.5) mm for k around +-1e8: each point is its own voxel with key exactly k.
  const double leaf = 1e-3;
  Ref<double> ref;
  std::vector<std::int64_t> expect;
  for (std::int64_t base : {-100000000ll, -99999990ll, -5ll, 99999000ll, 99999990ll}) {
    for (std::int64_t k = base; k < base + 10; ++k) {
      ref.push_back(P3<double>((k + 0.5) * leaf, (-k - 0.5) * leaf, (k / 2 + 0.5) * leaf));
      expect.push_back(k);
    }
  }
  feeler::VoxelGrid<double> grid({.leaf_size_m = leaf});
  const auto out = grid.downsample(ref);
  REQUIRE(out.centroids.size() == ref.size());
  CHECK(out.out_of_range == 0);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    CHECK(grid.keys()[i].x == expect[i]);
    CHECK(grid.keys()[i].y == -expect[i] - 1);
    CHECK(grid.keys()[i].z == expect[i] / 2);
    CHECK(out.centroids[i] == ref[i]);
  }
  check_against_reference(out, grid.keys(), feeler::test::ref_voxels<double>(ref, leaf, everywhere), ref.size());
  // A random cloud spread over +-1e5 m, with clusters so that voxels hold several points.
  Ref<double> spread = feeler::test::random_cloud<double>(99, {.n = 3000, .half_extent_m = 1e5});
  for (std::size_t i = 0; i < 1000; ++i) spread.push_back(spread[i] + P3<double>(2e-4, -3e-4, 1e-4));
  const auto spread_out = grid.downsample(spread);
  check_against_reference(spread_out, grid.keys(), feeler::test::ref_voxels<double>(spread, leaf, everywhere),
                          spread.size());
  CHECK(same_result(feeler::voxel_downsample(spread, leaf), spread_out));
  // 1e7 m at 1 mm is 1e10 leaves: out of the 32-bit index range, counted and dropped.
  const Ref<double> far = {P3<double>(1e7, 0, 0), P3<double>(0, -1e7, 0), P3<double>(1, 1, 1)};
  const auto far_out = grid.downsample(far);
  CHECK(far_out.out_of_range == 2);
  CHECK(far_out.counts.kept == 1);
  CHECK(far_out.centroids.size() == 1);
  check_against_reference(far_out, grid.keys(), feeler::test::ref_voxels<double>(far, leaf, everywhere), far.size());
}

TEST_CASE_TEMPLATE("VoxelGrid matches the std::map reference on seeded clouds, with and without a fused crop", M,
                   FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  for (std::uint64_t seed : {5u, 6u}) {
    CAPTURE(seed);
    const Ref<S> ref = feeler::test::random_cloud<S>(seed, {.n = 3000});
    const M model(ref);
    for (S leaf : {S(0.25), S(0.0625), S(0.01), S(0.3)}) {
      CAPTURE(leaf);
      feeler::VoxelGrid<S> grid({.leaf_size_m = leaf});
      const auto out = grid.downsample(model.cloud());
      check_against_reference(out, grid.keys(), feeler::test::ref_voxels<S>(ref, leaf, everywhere), ref.size());
      CHECK(out.counts.outside == 0);
      CHECK(same_result(feeler::voxel_downsample(model.cloud(), leaf), out));

      const feeler::Sphere<S> sphere{.center = P3<S>(S(0.125), 0, S(-0.25)), .radius_m = S(0.625)};
      const auto in_sphere = grid.downsample(model.cloud(), sphere);
      const auto want = feeler::test::ref_voxels<S>(
          ref, leaf, [&](const P3<S>& p) { return feeler::test::dist2(p, sphere.center) <= S(0.625) * S(0.625); });
      check_against_reference(in_sphere, grid.keys(), want, ref.size());
      CHECK(in_sphere.counts.outside == ref.size() - want.kept - want.non_finite);
      // Fused crop == crop, then voxelise.
      const auto cropped = feeler::crop(model.cloud(), sphere).points;
      const auto two_step = grid.downsample(cropped);
      CHECK(feeler::test::identical(two_step.centroids, in_sphere.centroids));
      CHECK(two_step.points_per_voxel == in_sphere.points_per_voxel);

      const feeler::Box<S> box{.min = P3<S>(S(-0.5), S(-0.5), 0), .max = P3<S>(S(0.25), S(0.5), S(0.75))};
      check_against_reference(grid.downsample(model.cloud(), box), grid.keys(),
                              feeler::test::ref_voxels<S>(ref, leaf, [&](const P3<S>& p) { return box.contains(p); }),
                              ref.size());
    }
  }
}

TEST_CASE_TEMPLATE("points exactly on voxel boundaries go to the voxel above (leaf 0.25)", M, FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  // A lattice of spacing 1/8 over [-1, 1]^3: every other plane is a voxel boundary, exactly.
  Ref<S> ref;
  for (int i = -8; i <= 8; ++i)
    for (int j = -8; j <= 8; ++j)
      for (int k = -8; k <= 8; ++k) ref.push_back(P3<S>(S(i) / 8, S(j) / 8, S(k) / 8));
  const M model(ref);
  feeler::VoxelGrid<S> grid({.leaf_size_m = S(0.25)});
  const auto out = grid.downsample(model.cloud());
  check_against_reference(out, grid.keys(), feeler::test::ref_voxels<S>(ref, S(0.25), everywhere), ref.size());
  // Independent expectation: voxels -4..4 per axis; voxel 4 holds only the plane at 1.0, the others 2 planes.
  CHECK(out.centroids.size() == 9 * 9 * 9);
  for (std::size_t v = 0; v < out.centroids.size(); ++v) {
    const auto& key = grid.keys()[v];
    std::uint32_t n = 1;
    for (int a : {key.x, key.y, key.z}) {
      REQUIRE(a >= -4);
      REQUIRE(a <= 4);
      n *= a == 4 ? 1 : 2;
    }
    CHECK(out.points_per_voxel[v] == n);
    // Centroid of {a/4, a/4 + 1/8} is a/4 + 1/16, exactly; of {1.0} it is 1.0.
    for (int d = 0; d < 3; ++d) {
      const int a = d == 0 ? key.x : d == 1 ? key.y : key.z;
      CHECK(out.centroids[v][d] == (a == 4 ? S(1) : S(a) / 4 + S(1) / 16));
    }
  }
}

TEST_CASE_TEMPLATE("voxelising empty, single-point, all-NaN, Inf and duplicate clouds", M, FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  feeler::VoxelGrid<S> grid;
  CHECK(grid.settings().leaf_size_m == S(0.01));
  {
    const M empty(Ref<S>{});
    const auto out = grid.downsample(empty.cloud());
    CHECK(out.centroids.empty());
    CHECK(out.points_per_voxel.empty());
    CHECK(out.counts.input == 0);
    CHECK(grid.keys().empty());
  }
  {
    const M single(Ref<S>{P3<S>(S(0.123), S(-4.5), S(2))});
    const auto out = grid.downsample(single.cloud());
    REQUIRE(out.centroids.size() == 1);
    CHECK(out.centroids[0] == P3<S>(S(0.123), S(-4.5), S(2)));  // the centroid of one point is the point
    CHECK(out.points_per_voxel[0] == 1);
  }
  {
    const M all_nan(Ref<S>(100, P3<S>(nan, nan, nan)));
    const auto out = grid.downsample(all_nan.cloud());
    CHECK(out.centroids.empty());
    CHECK(out.counts.non_finite == 100);
    CHECK(out.counts.kept == 0);
  }
  {
    const M with_inf(Ref<S>{P3<S>(inf, 0, 0), P3<S>(0, 0, 0), P3<S>(0, -inf, 0), P3<S>(S(0.001), 0, 0)});
    const auto out = grid.downsample(with_inf.cloud());
    REQUIRE(out.centroids.size() == 1);
    CHECK(out.points_per_voxel[0] == 2);
    CHECK(out.counts.non_finite == 2);
    CHECK(out.out_of_range == 0);
  }
  {
    // 1000 copies of one point: the centroid is the point (sums in double), count 1000.
    const P3<S> p(S(0.3), S(-0.7), S(1.9));
    Ref<S> dup(1000, p);
    dup.push_back(P3<S>(5, 5, 5));
    dup.push_back(p);
    const M model(dup);
    const auto out = grid.downsample(model.cloud());
    REQUIRE(out.centroids.size() == 2);
    CHECK(out.points_per_voxel == std::vector<std::uint32_t>{1001, 1});
    // Summing 1001 copies in double loses up to ~n/2 ulps of double: far below float resolution.
    const double tol = std::max(4.0 * std::numeric_limits<S>::epsilon(), 1e-12);
    CHECK((out.centroids[0] - p).template cast<double>().norm() <= tol * p.template cast<double>().norm());
    CHECK(out.centroids[1] == P3<S>(5, 5, 5));
  }
}

TEST_CASE_TEMPLATE("voxel output order is first occurrence, and deterministic", S, float, double) {
  // Input visits voxels 3, 1, 3, 2, 1, 0: output must be 3, 1, 2, 0.
  const Ref<S> ref = {P3<S>(S(3.5), 0, 0), P3<S>(S(1.5), 0, 0),  P3<S>(S(3.25), 0, 0),
                      P3<S>(S(2.5), 0, 0), P3<S>(S(1.75), 0, 0), P3<S>(S(0.5), 0, 0)};
  feeler::VoxelGrid<S> grid({.leaf_size_m = 1});
  const auto out = grid.downsample(ref);
  REQUIRE(out.centroids.size() == 4);
  CHECK(out.centroids[0].x() == S(3.375));
  CHECK(out.centroids[1].x() == S(1.625));
  CHECK(out.centroids[2].x() == S(2.5));
  CHECK(out.centroids[3].x() == S(0.5));
  CHECK(out.points_per_voxel == std::vector<std::uint32_t>{2, 2, 1, 1});
  const std::vector<feeler::VoxelKey> keys = {{3, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 0}};
  CHECK(grid.keys() == keys);
}

TEST_CASE_TEMPLATE("a reused VoxelGrid gives the same results as a fresh one (no state leaks)", S, float, double) {
  const Ref<S> big = feeler::test::random_cloud<S>(21, {.n = 20000, .half_extent_m = 2});  // grows the table
  const Ref<S> small = feeler::test::random_cloud<S>(22, {.n = 300});
  const Ref<S> other = feeler::test::random_cloud<S>(23, {.n = 3000});
  const typename feeler::VoxelGrid<S>::Settings settings{.leaf_size_m = S(0.05)};
  auto fresh = [&](const Ref<S>& c) { return feeler::VoxelGrid<S>(settings).downsample(c); };

  feeler::VoxelGrid<S> grid(settings);
  const auto small_first = grid.downsample(small);
  CHECK(same_result(small_first, fresh(small)));
  CHECK(same_result(grid.downsample(big), fresh(big)));
  CHECK(same_result(grid.downsample(small), small_first));
  CHECK(same_result(grid.downsample(other), fresh(other)));
  CHECK(same_result(grid.downsample(Ref<S>{}), fresh(Ref<S>{})));
  CHECK(same_result(grid.downsample(small), small_first));

  // downsample_into over a result that still holds a bigger previous frame.
  feeler::VoxelResult<S> reused = grid.downsample(big);
  grid.downsample_into(small, feeler::Everywhere{}, reused);
  CHECK(same_result(reused, small_first));
  const feeler::Sphere<S> sphere{.radius_m = S(0.5)};
  grid.downsample_into(other, sphere, reused);
  CHECK(same_result(reused, feeler::VoxelGrid<S>(settings).downsample(other, sphere)));
  check_against_reference(
      reused, grid.keys(),
      feeler::test::ref_voxels<S>(other, settings.leaf_size_m, [&](const P3<S>& p) { return sphere.contains(p); }),
      other.size());
}

TEST_CASE_TEMPLATE("VoxelGrid::Settings validation: leaf_size_m must be finite and > 0", S, float, double) {
  using Settings = typename feeler::VoxelGrid<S>::Settings;
  for (S bad : {S(0), S(-0.01), std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity(),
                -std::numeric_limits<S>::infinity()}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH_AS(feeler::VoxelGrid<S>(Settings{.leaf_size_m = bad}), doctest::Contains("leaf_size_m"),
                         feeler::InvalidArgument);
    CHECK_THROWS_AS(feeler::voxel_downsample(Ref<S>{}, bad), feeler::InvalidArgument);
  }
  CHECK_NOTHROW(feeler::VoxelGrid<S>(Settings{.leaf_size_m = S(1e-6)}));
}

// Found by tests/fuzz/cloud: points outside the region share a four-lane block with points inside, and
// their lanes (1e20, NaN) were converted to integers, which is undefined (the sanitizer pass catches it).
TEST_CASE("a fused crop with wild points beside the kept ones: the kept ones' voxels, nothing undefined") {
  using namespace feeler;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const Cloud<float> cloud{{0.105f, 0.0f, 0.5f}, {1e20f, 0.0f, 0.5f},    {nan, 0.0f, 0.5f},   {0.0f, -3e38f, inf},
                           {0.0f, 0.0f, 0.505f}, {-1e20f, 1e20f, 1e20f}, {0.0f, 0.0f, -2e9f}, {0.1f, 0.0f, 0.5f}};
  VoxelGrid<float> grid({.leaf_size_m = 0.01f});
  for (const bool region : {true, false}) {
    const VoxelResult<float> r =
        region ? grid.downsample(
                     cloud,
                     ReachAboveGround<float>{{Point3<float>(0, 0, 0.5f), 0.5f}, GroundPlane<float>::level(0.3f), 0.0f})
               : grid.downsample(cloud);
    // Inside the reach: points 0, 4 and 7, in voxels (10, 0, 50), (0, 0, 50), (10, 0, 50). Everywhere also
    // keeps the finite points whose keys exist: point 6 at z = -2e9 m is beyond 2^31 centimetre leaves.
    REQUIRE(r.centroids.size() == 2);
    CHECK(r.points_per_voxel[0] == 2);
    CHECK(r.centroids[0].x() == doctest::Approx(0.1025f));
    CHECK(r.points_per_voxel[1] == 1);
    CHECK(r.counts.non_finite == 2);
    if (!region) CHECK(r.out_of_range == 3);
  }
}
