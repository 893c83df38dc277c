// VoxelCounter against the std::map reference of voxel_test (64-bit keys): the voxels VoxelGrid would give,
// counted without centroids, on seeded clouds of every model, with and without a region, across reuse.
#include <cmath>
#include <limits>

#include <doctest/doctest.h>

#include "feeler/cloud.hpp"
#include "support/cloud_fixtures.hpp"

namespace {

using feeler::test::Ref;

using feeler::test::P3;

template <class S>
void check_count(const feeler::VoxelCount& got, const feeler::test::RefVoxels<S>& want, std::size_t input) {
  CHECK(got.voxels == want.voxels.size());
  CHECK(got.counts.input == input);
  CHECK(got.counts.kept == want.kept);
  CHECK(got.counts.non_finite == want.non_finite);
  CHECK(got.out_of_range == want.out_of_range);
  CHECK(got.counts.input == got.counts.kept + got.counts.non_finite + got.counts.outside + got.out_of_range);
}

using feeler::test::everywhere;

}  // namespace

TEST_CASE_TEMPLATE("VoxelCounter counts the voxels of the std::map reference, with and without a region", M,
                   FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  for (std::uint64_t seed : {5u, 6u}) {
    CAPTURE(seed);
    const Ref<S> ref = feeler::test::random_cloud<S>(seed, {.n = 3000});
    const M model(ref);
    // 0.3 and 0.01 give bricks of several voxels and voxels of several points; 0.0625 puts points on faces.
    for (S leaf : {S(0.25), S(0.0625), S(0.01), S(0.3)}) {
      CAPTURE(leaf);
      feeler::VoxelCounter<S> counter({.leaf_size_m = leaf});
      const auto counted = counter.count(model.cloud());
      check_count(counted, feeler::test::ref_voxels<S>(ref, leaf, everywhere), ref.size());
      const feeler::Sphere<S> sphere{.center = P3<S>(S(0.125), 0, S(-0.25)), .radius_m = S(0.625)};
      check_count(counter.count(model.cloud(), sphere),
                  feeler::test::ref_voxels<S>(ref, leaf, [&](const P3<S>& p) { return sphere.contains(p); }),
                  ref.size());
      // The same voxels as VoxelGrid's, the same counts.
      feeler::VoxelGrid<S> grid({.leaf_size_m = leaf});
      const auto voxels = grid.downsample(model.cloud());
      CHECK(counted.voxels == voxels.centroids.size());
      CHECK(counted.counts.outside == voxels.counts.outside);
    }
  }
}

TEST_CASE_TEMPLATE("VoxelCounter: negative, boundary and far voxels; empty and all-NaN clouds; reuse", S, float,
                   double) {
  feeler::VoxelCounter<S> counter({.leaf_size_m = S(0.25)});
  // Eight voxels around the origin, each corner of a brick boundary (keys -1 and 0 on every axis), twice each.
  Ref<S> corners;
  for (S x : {S(-0.125), S(0.125)})
    for (S y : {S(-0.125), S(0.125)})
      for (S z : {S(-0.125), S(0.125)}) corners.insert(corners.end(), 2, P3<S>(x, y, z));
  CHECK(counter.count(corners).voxels == 8);
  // Points exactly on a face go to the voxel above: 0.25 and 0.5 are voxels 1 and 2, -0.25 is voxel -1.
  const Ref<S> faces = {P3<S>(S(0.25), 0, 0), P3<S>(S(0.5), 0, 0), P3<S>(S(-0.25), 0, 0), P3<S>(S(0.3), 0, 0)};
  CHECK(counter.count(faces).voxels == 3);
  // Beyond the 32-bit index range: counted and dropped.
  const Ref<S> far = {P3<S>(S(1e9), 0, 0), P3<S>(0, 0, 0)};
  const auto f = counter.count(far);
  CHECK(f.voxels == 1);
  CHECK(f.out_of_range == 1);
  CHECK(f.counts.kept == 1);
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const auto none = counter.count(Ref<S>{P3<S>(nan, 0, 0), P3<S>(0, nan, 0)});
  CHECK(none.voxels == 0);
  CHECK(none.counts.non_finite == 2);
  CHECK(counter.count(Ref<S>{}).voxels == 0);
  // A big frame, then a small one: nothing of the big one stays counted.
  const Ref<S> big = feeler::test::random_cloud<S>(21, {.n = 20000, .half_extent_m = 2});
  const Ref<S> small = feeler::test::random_cloud<S>(22, {.n = 300});
  const std::size_t small_fresh = feeler::VoxelCounter<S>({.leaf_size_m = S(0.05)}).count(small).voxels;
  feeler::VoxelCounter<S> reused({.leaf_size_m = S(0.05)});
  CHECK(reused.count(big).voxels == feeler::test::ref_voxels<S>(big, S(0.05), everywhere).voxels.size());
  CHECK(reused.count(small).voxels == small_fresh);
  CHECK(small_fresh == feeler::test::ref_voxels<S>(small, S(0.05), everywhere).voxels.size());
  CHECK(reused.count(corners).voxels == 8);
}

TEST_CASE_TEMPLATE("VoxelCounter::Settings validation: leaf_size_m must be finite and > 0", S, float, double) {
  for (S bad : {S(0), S(-0.01), std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity()}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH_AS(feeler::VoxelCounter<S>({.leaf_size_m = bad}), doctest::Contains("leaf_size_m"),
                         feeler::InvalidArgument);
  }
}
