// The four-points-at-a-time paths (contiguous float clouds) and the per-point loops (the other
// models), the same tests for both: every cloud size around a block, NaN/Inf in any lane, user
// regions, the agent's reach above a level or tilted ground plane, and more voxels than the
// recent-voxel cache holds, each against the brute-force references.
#include <cmath>
#include <limits>
#include <vector>

#include <doctest/doctest.h>

#include "feeler/cloud.hpp"
#include "support/cloud_fixtures.hpp"

namespace {

using feeler::test::finite3;
using feeler::test::Ref;

using feeler::test::P3;

/// A user region with no block path: a slab |y| <= 0.3, through contains() lane by lane.
struct Slab {
  template <class S>
  bool contains(const P3<S>& p) const {
    return std::abs(p.y()) <= S(0.3);
  }
};

template <class S, class Inside>
feeler::FilterCounts ref_counts(const Ref<S>& cloud, Inside inside, std::vector<std::uint32_t>& idx) {
  feeler::FilterCounts c{.input = cloud.size()};
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!finite3(cloud[i]))
      ++c.non_finite;
    else if (inside(cloud[i]))
      ++c.kept, idx.push_back(static_cast<std::uint32_t>(i));
    else
      ++c.outside;
  }
  return c;
}

bool same_counts(const feeler::FilterCounts& a, const feeler::FilterCounts& b) {
  return a.input == b.input && a.kept == b.kept && a.non_finite == b.non_finite && a.outside == b.outside;
}

/// Points 0..n-1 cycling through inside, outside, NaN in one coordinate, +Inf, -Inf and finite
/// points so far out that the squared distance overflows, so each lane position sees each kind.
template <class S>
Ref<S> mixed_cloud(std::size_t n) {
  constexpr S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  const S huge = std::numeric_limits<S>::max() / 2;
  Ref<S> out;
  for (std::size_t i = 0; i < n; ++i) {
    const S t = S(i % 7) / 10;
    switch ((i * 5 + i / 7) % 7) {
      case 0:
        out.push_back(P3<S>(t, -t, S(0.5)));
        break;
      case 1:
        out.push_back(P3<S>(S(3) + t, t, 0));
        break;
      case 2:
        out.push_back(P3<S>(t, nan, 0));
        break;
      case 3:
        out.push_back(P3<S>(0, 0, inf));
        break;
      case 4:
        out.push_back(P3<S>(-inf, t, 0));
        break;
      case 5:
        out.push_back(P3<S>(huge, 0, 0));
        break;
      default:
        out.push_back(P3<S>(S(-0.25), t, S(0.125) + t));
        break;
    }
  }
  return out;
}

}  // namespace

TEST_CASE_TEMPLATE("crops agree with brute force at every size around a block, any lane NaN or Inf", M,
                   FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  const feeler::Sphere<S> sphere{.center = P3<S>(0, 0, S(0.25)), .radius_m = S(0.9)};
  const feeler::Box<S> box{.min = P3<S>(S(-0.5), S(-0.5), S(-0.5)), .max = P3<S>(S(0.5), S(0.5), S(0.75))};
  for (std::size_t n = 0; n <= 37; ++n) {
    CAPTURE(n);
    const Ref<S> ref = mixed_cloud<S>(n);
    const M model(ref);
    auto check = [&](const auto& region, auto inside) {
      std::vector<std::uint32_t> want_idx;
      const feeler::FilterCounts want = ref_counts(ref, inside, want_idx);
      const auto got = feeler::crop_indices(model.cloud(), region);
      CHECK(same_counts(got.counts, want));
      CHECK(got.indices == want_idx);
      const auto points = feeler::crop(model.cloud(), region).points;
      REQUIRE(points.size() == want_idx.size());
      for (std::size_t k = 0; k < points.size(); ++k) CHECK(points[k] == ref[want_idx[k]]);
    };
    check(sphere, [&](const P3<S>& p) { return feeler::test::dist2(p, sphere.center) <= S(0.81); });
    check(box, [&](const P3<S>& p) {
      for (int d = 0; d < 3; ++d)
        if (p[d] < box.min[d] || p[d] > box.max[d]) return false;
      return true;
    });
    check(feeler::Everywhere{}, [](const P3<S>&) { return true; });
    check(Slab{}, [](const P3<S>& p) { return std::abs(p.y()) <= S(0.3); });
    // The agent's crop: before the ground plane it was "reach and y < ground_y - clearance".
    const feeler::ReachAboveGround<S> level{sphere, feeler::GroundPlane<S>::level(S(0.3)), S(0.02)};
    check(level,
          [&](const P3<S>& p) { return feeler::test::dist2(p, sphere.center) <= S(0.81) && p.y() < S(0.3) - S(0.02); });
    const P3<S> up = P3<S>(S(0.1), S(-1), S(0.2)).normalized();
    const feeler::ReachAboveGround<S> tilted{sphere, {up, S(0.25)}, S(0.05)};
    check(tilted, [&](const P3<S>& p) {
      return feeler::test::dist2(p, sphere.center) <= S(0.81) &&
             (up.x() * p.x() + up.y() * p.y()) + up.z() * p.z() > S(0.05) - S(0.25);
    });
  }
}

TEST_CASE_TEMPLATE("ReachAboveGround on a level plane decides as y < ground_y - clearance, bit for bit", M,
                   FEELER_ALL_CLOUD_MODELS) {
  // y walks ulp by ulp across the threshold, where height = ground_y - y > clearance (rounded
  // differently) would disagree; x and z move so every lane sees both sides.
  using S = typename M::Scalar;
  const S ground_y = S(0.3), clearance = S(0.02), threshold = ground_y - clearance;
  Ref<S> ref;
  S y = threshold;
  for (int k = 0; k < 40; ++k) y = std::nextafter(y, S(-1));
  for (int k = 0; k < 81; ++k, y = std::nextafter(y, S(1))) ref.push_back(P3<S>(S(k % 5) / 10, y, S(k % 3) / 10));
  const M model(ref);
  const feeler::ReachAboveGround<S> region{{P3<S>::Zero(), S(1)}, feeler::GroundPlane<S>::level(ground_y), clearance};
  const auto got = feeler::crop_indices(model.cloud(), region);
  std::vector<std::uint32_t> want;
  for (std::size_t i = 0; i < ref.size(); ++i)
    if (ref[i].y() < threshold) want.push_back(static_cast<std::uint32_t>(i));
  CHECK(want.size() == 40);
  CHECK(got.indices == want);
  CHECK(got.counts.outside == ref.size() - want.size());
}

TEST_CASE("ReachAboveGround refuses a ground normal that is not a unit vector") {
  feeler::ReachAboveGround<float> region;
  region.ground.up = {0, -2, 0};
  CHECK_THROWS_AS(feeler::crop(feeler::Cloud<float>{}, region), feeler::InvalidArgument);
  region.ground.up = {0, -1, 0};
  region.ground_clearance_m = -0.01f;
  CHECK_THROWS_AS(feeler::crop(feeler::Cloud<float>{}, region), feeler::InvalidArgument);
}

TEST_CASE_TEMPLATE("VoxelGrid agrees with the map reference at every size around a block", M, FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  const S leaf = S(0.0625);
  const feeler::Sphere<S> sphere{.center = P3<S>(0, 0, S(0.25)), .radius_m = S(0.9)};
  const feeler::ReachAboveGround<S> reach{sphere, feeler::GroundPlane<S>::level(S(0.3)), S(0.02)};
  feeler::VoxelGrid<S> grid({.leaf_size_m = leaf});
  for (std::size_t n = 0; n <= 37; ++n) {
    for (const bool above_ground : {false, true}) {
      CAPTURE(n);
      CAPTURE(above_ground);
      const Ref<S> ref = mixed_cloud<S>(n);
      const M model(ref);
      const auto got = above_ground ? grid.downsample(model.cloud(), reach) : grid.downsample(model.cloud(), sphere);
      const auto want = feeler::test::ref_voxels<S>(ref, leaf, [&](const P3<S>& p) {
        return feeler::test::dist2(p, sphere.center) <= S(0.81) && (!above_ground || p.y() < S(0.3) - S(0.02));
      });
      REQUIRE(got.centroids.size() == want.voxels.size());
      for (std::size_t v = 0; v < want.voxels.size(); ++v) {
        CHECK(grid.keys()[v].x == want.voxels[v].x);
        CHECK(grid.keys()[v].y == want.voxels[v].y);
        CHECK(grid.keys()[v].z == want.voxels[v].z);
        CHECK(got.points_per_voxel[v] == want.voxels[v].n);
        CHECK(feeler::test::close(got.centroids[v], want.voxels[v].centroid));
      }
      CHECK(got.counts.kept == want.kept);
      CHECK(got.counts.non_finite == want.non_finite);
      CHECK(got.counts.input == n);
      CHECK(got.counts.input == got.counts.kept + got.counts.non_finite + got.counts.outside + got.out_of_range);
    }
  }
}

TEST_CASE_TEMPLATE("VoxelGrid agrees with the map reference over runs of blocks in and out of reach, around voxel 0", M,
                   FEELER_ALL_CLOUD_MODELS) {
  // Runs of 1 to 4 blocks inside, then outside (some NaN), at every alignment: the scan stops and
  // resumes at each of a block pair's two positions. Inside points straddle 0 on x and y, exact
  // negative voxel boundaries included, where truncated and floored indices differ.
  using S = typename M::Scalar;
  const S leaf = S(0.0625);
  const feeler::Sphere<S> sphere{.center = P3<S>(0, 0, S(0.25)), .radius_m = S(0.5)};
  feeler::VoxelGrid<S> grid({.leaf_size_m = leaf});
  for (std::size_t n = 0; n <= 130; n += 1) {
    CAPTURE(n);
    Ref<S> ref;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t block = i / 4;
      const bool in = (block * 7 + block / 3) % 5 < 2;
      const S t = S(static_cast<int>(i % 9) - 4);
      if (in)
        ref.push_back(P3<S>(t * leaf / 2, S(static_cast<int>(i / 9 % 5) - 2) * S(0.02), S(0.25) + S(i % 4) * leaf / 4));
      else if (i % 3 == 0)
        ref.push_back(P3<S>(std::numeric_limits<S>::quiet_NaN(), 0, 0));
      else
        ref.push_back(P3<S>(S(3) + t, 0, S(0.25)));
    }
    const M model(ref);
    const auto got = grid.downsample(model.cloud(), sphere);
    const auto want = feeler::test::ref_voxels<S>(
        ref, leaf, [&](const P3<S>& p) { return feeler::test::dist2(p, sphere.center) <= S(0.25); });
    REQUIRE(got.centroids.size() == want.voxels.size());
    std::size_t bad = 0;
    for (std::size_t v = 0; v < want.voxels.size(); ++v) {
      bad += !(grid.keys()[v].x == want.voxels[v].x && grid.keys()[v].y == want.voxels[v].y &&
               grid.keys()[v].z == want.voxels[v].z && got.points_per_voxel[v] == want.voxels[v].n &&
               feeler::test::close(got.centroids[v], want.voxels[v].centroid));
    }
    CHECK(bad == 0);
    CHECK(got.counts.kept == want.kept);
    CHECK(got.counts.non_finite == want.non_finite);
    CHECK(got.counts.input == got.counts.kept + got.counts.non_finite + got.counts.outside + got.out_of_range);
  }
}

TEST_CASE_TEMPLATE("VoxelGrid keeps apart voxels that share a recent-voxel cache slot", M, FEELER_ALL_CLOUD_MODELS) {
  // Keys whose slots (x + 31 y + 127 z mod 512) agree, cycled within each block so that every
  // lane evicts its neighbour's entry: z 512 apart; and x 31 apart against y 1 apart, with x 543.
  using S = typename M::Scalar;
  using Keys = std::vector<P3<S>>;
  for (const Keys& same_slot :
       {Keys{P3<S>(0, 0, 0), P3<S>(0, 0, 512)}, Keys{P3<S>(31, 0, 0), P3<S>(0, 1, 0), P3<S>(543, 0, 0)}}) {
    Ref<S> ref;
    for (std::size_t i = 0; i < 13; ++i) ref.push_back(same_slot[i % same_slot.size()] + P3<S>::Constant(S(0.5)));
    const M model(ref);
    feeler::VoxelGrid<S> grid({.leaf_size_m = S(1)});
    const auto got = grid.downsample(model.cloud());
    const auto want = feeler::test::ref_voxels<S>(ref, S(1), [](const P3<S>&) { return true; });
    REQUIRE(got.centroids.size() == same_slot.size());
    REQUIRE(want.voxels.size() == same_slot.size());
    for (std::size_t v = 0; v < want.voxels.size(); ++v) {
      CHECK(got.points_per_voxel[v] == want.voxels[v].n);
      CHECK(got.centroids[v] == want.voxels[v].centroid);
    }
  }
}

TEST_CASE_TEMPLATE("VoxelGrid is exact with far more voxels than its recent-voxel cache, revisited out of order", M,
                   FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  // 4,000 voxels visited three times in a scrambled order: entries are evicted and come back.
  Ref<S> ref;
  for (int pass = 0; pass < 3; ++pass)
    for (std::uint32_t i = 0; i < 4000; ++i) {
      const std::uint32_t v = static_cast<std::uint32_t>((i * 3761ull + static_cast<std::uint64_t>(pass) * 977) % 4000);
      ref.push_back(P3<S>(S(v % 20) + S(0.25) + S(pass) / 8, S(v / 20 % 20) + S(0.5), S(v / 400) + S(0.75)));
    }
  const M model(ref);
  feeler::VoxelGrid<S> grid({.leaf_size_m = S(1)});
  const auto got = grid.downsample(model.cloud());
  const auto want = feeler::test::ref_voxels<S>(ref, S(1), [](const P3<S>&) { return true; });
  REQUIRE(got.centroids.size() == 4000);
  REQUIRE(want.voxels.size() == 4000);
  std::size_t bad = 0;
  for (std::size_t v = 0; v < 4000; ++v) {
    bad += !(grid.keys()[v].x == want.voxels[v].x && grid.keys()[v].y == want.voxels[v].y &&
             grid.keys()[v].z == want.voxels[v].z && got.points_per_voxel[v] == 3 &&
             feeler::test::close(got.centroids[v], want.voxels[v].centroid));
  }
  CHECK(bad == 0);
  // Reuse: a second, different frame through the same grid starts from an empty cache.
  const Ref<S> small = {P3<S>(S(0.5), S(0.5), S(0.5)), P3<S>(S(0.25), S(0.75), S(0.5))};
  const auto again = grid.downsample(M(small).cloud());
  REQUIRE(again.centroids.size() == 1);
  CHECK(again.points_per_voxel[0] == 2);
  CHECK(again.centroids[0].isApprox(P3<S>(S(0.375), S(0.625), S(0.5))));
}

TEST_CASE_TEMPLATE("VoxelGrid with a sphere too large for 32-bit keys still counts the keys it cannot form", M,
                   FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  // At 1 mm, 1e7 m is 1e10 leaves: beyond int32. A small sphere skips the key check; this one must not.
  const Ref<S> ref = {P3<S>(S(1e7), 0, 0), P3<S>(S(0.5), S(0.5), S(0.5)), P3<S>(0, S(-1e7), 0),
                      P3<S>(S(0.5), S(0.5), S(0.5)), P3<S>(S(2e7), 0, 0)};
  const M model(ref);
  feeler::VoxelGrid<S> grid({.leaf_size_m = S(1e-3)});
  const auto big = grid.downsample(model.cloud(), feeler::Sphere<S>{.center = P3<S>::Zero(), .radius_m = S(1.5e7)});
  CHECK(big.out_of_range == 2);  // 2e7 m is outside the sphere
  CHECK(big.counts.outside == 1);
  CHECK(big.counts.kept == 2);
  REQUIRE(big.centroids.size() == 1);
  CHECK(big.points_per_voxel[0] == 2);
  const auto small = grid.downsample(model.cloud(), feeler::Sphere<S>{.center = P3<S>::Zero(), .radius_m = S(1)});
  CHECK(small.out_of_range == 0);
  CHECK(small.counts.outside == 3);
  CHECK(small.counts.kept == 2);
}
