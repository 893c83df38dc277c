// FrameVoxels, the one read of a frame for the gist and the object, against the two passes it replaces
// (VoxelCounter over the whole frame, VoxelGrid inside the region), which voxel_test and voxel_count_test
// check against the std::map reference: equal counts, and centroids equal bit for bit.
#include <cmath>
#include <cstring>
#include <limits>

#include <doctest/doctest.h>

#include "feeler/cloud.hpp"
#include "support/cloud_fixtures.hpp"

namespace {

using feeler::test::Ref;

using feeler::test::check_counts;
using feeler::test::P3;

/// One pass of `frame` against the two separate passes, with fresh and with reused objects.
template <class S, class C, class R>
void check_against_separate(feeler::FrameVoxels<S>& fused, const C& frame, const R& region, S leaf) {
  const feeler::FrameVoxelsResult<S> got = fused.measure(frame, region);
  const feeler::VoxelCount whole = feeler::VoxelCounter<S>({.leaf_size_m = leaf}).count(frame);
  const feeler::VoxelResult<S> object = feeler::VoxelGrid<S>({.leaf_size_m = leaf}).downsample(frame, region);
  CHECK(got.frame.voxels == whole.voxels);
  CHECK(got.frame.out_of_range == whole.out_of_range);
  check_counts(got.frame.counts, whole.counts);
  CHECK(feeler::test::identical(got.object.centroids, object.centroids));
  CHECK(got.object.points_per_voxel == object.points_per_voxel);
  CHECK(got.object.out_of_range == object.out_of_range);
  check_counts(got.object.counts, object.counts);
}

}  // namespace

TEST_CASE_TEMPLATE("FrameVoxels gives VoxelCounter's count and VoxelGrid's centroids bit for bit", M,
                   FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  for (std::uint64_t seed : {11u, 12u}) {
    CAPTURE(seed);
    const Ref<S> ref = feeler::test::random_cloud<S>(seed, {.n = 4001});  // a partial last block
    const M model(ref);
    for (S leaf : {S(0.25), S(0.0625), S(0.01)}) {
      CAPTURE(leaf);
      feeler::FrameVoxels<S> fused({.leaf_size_m = leaf});  // reused across the regions below
      check_against_separate(fused, model.cloud(), feeler::Everywhere{}, leaf);
      check_against_separate(fused, model.cloud(), feeler::Sphere<S>{P3<S>(S(0.125), 0, S(-0.25)), S(0.625)}, leaf);
      check_against_separate(fused, model.cloud(), feeler::Box<S>{P3<S>(-0.5, -0.25, 0), P3<S>(0.5, 0.25, 1)}, leaf);
      // The agent's crop: level ground, and ground tilted about x.
      check_against_separate(fused, model.cloud(), feeler::ReachAboveGround<S>{{P3<S>::Zero(), S(0.9)}, {}, S(0.02)},
                             leaf);
      const S t = S(0.1);
      const feeler::GroundPlane<S> tilted{P3<S>(0, -std::cos(t), std::sin(t)), S(0.3)};
      check_against_separate(fused, model.cloud(),
                             feeler::ReachAboveGround<S>{{P3<S>::Zero(), S(0.9)}, tilted, S(0.02)}, leaf);
    }
  }
}

TEST_CASE_TEMPLATE("FrameVoxels: far, infinite and NaN points, an empty frame, and reuse", S, float, double) {
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  feeler::FrameVoxels<S> fused({.leaf_size_m = S(0.25)});
  const feeler::Sphere<S> reach{P3<S>::Zero(), S(1)};
  // The gist counts every finite point, the object only those within reach; a voxel index beyond
  // 32 bits is dropped from both, an infinite point from neither count of kept.
  const Ref<S> frame = {P3<S>(S(0.1), 0, 0), P3<S>(S(0.1), 0, 0), P3<S>(S(2), 0, 0),        P3<S>(S(1e9), 0, 0),
                        P3<S>(inf, 0, 0),    P3<S>(0, nan, 0),    P3<S>(S(-0.6), S(0.3), 0)};
  const auto r = fused.measure(frame, reach);
  CHECK(r.frame.voxels == 3);  // 0.1 (twice), 2 and -0.6
  CHECK(r.frame.out_of_range == 1);
  CHECK(r.frame.counts.kept == 4);
  CHECK(r.frame.counts.non_finite == 2);
  CHECK(r.object.centroids.size() == 2);
  CHECK(r.object.points_per_voxel == std::vector<std::uint32_t>{2, 1});
  CHECK(r.object.counts.kept == 3);
  CHECK(r.object.counts.outside == 2);  // 2 m and 1e9 m: finite, out of reach
  check_against_separate(fused, frame, reach, S(0.25));

  const auto empty = fused.measure(Ref<S>{}, reach);
  CHECK(empty.frame.voxels == 0);
  CHECK(empty.object.centroids.empty());
  CHECK(empty.object.counts.input == 0);
  // A big frame, then a small one: nothing of the big one stays.
  const Ref<S> big = feeler::test::random_cloud<S>(31, {.n = 20000, .half_extent_m = 2});
  const Ref<S> small = feeler::test::random_cloud<S>(32, {.n = 300});
  check_against_separate(fused, big, reach, S(0.25));
  check_against_separate(fused, small, reach, S(0.25));
}

TEST_CASE_TEMPLATE("FrameVoxels::Settings validation: leaf_size_m must be finite and > 0", S, float, double) {
  for (S bad : {S(0), S(-0.01), std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity()}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH_AS(feeler::FrameVoxels<S>({.leaf_size_m = bad}), doctest::Contains("leaf_size_m"),
                         feeler::InvalidArgument);
  }
}
