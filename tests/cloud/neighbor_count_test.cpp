// radius_neighbor_counts (nanoflann over the cloud) against O(n^2) counting, for every model.
#include <cmath>
#include <limits>
#include <vector>

#include <doctest/doctest.h>

#include "feeler/cloud.hpp"
#include "support/cloud_fixtures.hpp"
#include "support/draws.hpp"

namespace {

using feeler::test::finite3;
using feeler::test::Ref;

using feeler::test::P3;

template <class S>
void check_against_reference(const Ref<S>& ref, const feeler::NeighborCounts& got, S r) {
  const auto want = feeler::test::ref_neighbor_counts(ref, r);
  REQUIRE(got.counts.size() == ref.size());
  std::size_t mismatches = 0, finite = 0;
  std::uint32_t max_count = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    mismatches += got.counts[i] != want[i];
    max_count = std::max(max_count, want[i]);
    finite += finite3(ref[i]);
    if (finite3(ref[i])) CHECK(got.counts[i] >= 1);  // the point itself
  }
  CHECK(mismatches == 0);
  CHECK(got.max_count == max_count);
  CHECK(got.points.input == ref.size());
  CHECK(got.points.kept == finite);
  CHECK(got.points.non_finite == ref.size() - finite);
  CHECK(got.points.input == got.points.kept + got.points.non_finite + got.points.outside);
}

}  // namespace

TEST_CASE_TEMPLATE("radius_neighbor_counts equals O(n^2) counting on seeded clouds", M, FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  for (std::uint64_t seed : {51u, 52u}) {
    CAPTURE(seed);
    // Seed 51 has NaN/Inf (the tree indexes a finite subset); seed 52 is all finite (no copy at all).
    const double nan_share = seed == 51 ? 0.1 : 0.0, inf_share = seed == 51 ? 0.02 : 0.0;
    const Ref<S> ref = feeler::test::random_cloud<S>(
        seed, {.n = 1500, .half_extent_m = 0.5, .nan_share = nan_share, .inf_share = inf_share});
    const M model(ref);
    for (S r : {S(0.02), S(0.05), S(0.2)}) {
      CAPTURE(r);
      const auto got = feeler::radius_neighbor_counts(model.cloud(), r);
      check_against_reference(ref, got, r);
      CHECK(feeler::radius_neighbor_counts(model.cloud(), r).counts == got.counts);
    }
  }
}

TEST_CASE_TEMPLATE("neighbour counts on a lattice: neighbours exactly r away are not counted", S, float, double) {
  Ref<S> ref;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) ref.push_back(P3<S>(S(i) / 4, S(j) / 4, S(k) / 4));
  // r = 0.25: only the point itself (lattice neighbours are exactly r away, and "closer" is strict).
  const auto exact = feeler::radius_neighbor_counts(ref, S(0.25));
  for (auto c : exact.counts) CHECK(c == 1);
  // Just above 0.25: the point and its face neighbours (6 inside, fewer on faces, edges, corners).
  const auto above = feeler::radius_neighbor_counts(ref, std::nextafter(S(0.25), S(1)));
  CHECK(above.max_count == 7);
  CHECK(above.counts[0] == 4);  // a corner: itself + 3
  check_against_reference(ref, above, std::nextafter(S(0.25), S(1)));
}

TEST_CASE_TEMPLATE("neighbour counts on empty, single, all-NaN, Inf, duplicate and huge-coordinate clouds", M,
                   FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  {
    const M empty(Ref<S>{});
    const auto got = feeler::radius_neighbor_counts(empty.cloud(), S(0.1));
    CHECK(got.counts.empty());
    CHECK(got.max_count == 0);
  }
  {
    const M single(Ref<S>{P3<S>(1, 1, 1)});
    CHECK(feeler::radius_neighbor_counts(single.cloud(), S(0.1)).counts == std::vector<std::uint32_t>{1});
  }
  {
    const M all_nan(Ref<S>(40, P3<S>(nan, nan, nan)));
    const auto got = feeler::radius_neighbor_counts(all_nan.cloud(), S(0.1));
    CHECK(got.counts == std::vector<std::uint32_t>(40, 0));
    CHECK(got.points.non_finite == 40);
  }
  {
    const Ref<S> ref = {P3<S>(inf, 0, 0), P3<S>(0, 0, 0), P3<S>(0, -inf, 0), P3<S>(S(0.05), 0, 0), P3<S>(0, nan, 0)};
    const M model(ref);
    const auto got = feeler::radius_neighbor_counts(model.cloud(), S(0.1));
    CHECK(got.counts == std::vector<std::uint32_t>{0, 2, 0, 2, 0});
    check_against_reference(ref, got, S(0.1));
  }
  {
    // 50 copies of a point, plus one neighbour: each copy sees all copies (distance 0) and the neighbour.
    Ref<S> ref(50, P3<S>(S(0.5), S(0.5), S(0.5)));
    ref.push_back(P3<S>(S(0.5), S(0.55), S(0.5)));
    const M model(ref);
    const auto got = feeler::radius_neighbor_counts(model.cloud(), S(0.1));
    CHECK(got.counts[0] == 51);
    CHECK(got.counts[50] == 51);
    check_against_reference(ref, got, S(0.1));
  }
  {
    // Far from the origin: clusters at +-1e5 m in double, +-1e3 m in float.
    const double far = std::is_same_v<S, double> ? 1e5 : 1e3;
    const S r = S(0.01);
    Ref<S> ref;
    feeler::test::Rng rng{53};
    for (int c = 0; c < 10; ++c) {
      const Eigen::Vector3d centre = feeler::test::uniform3(rng, -far, far);
      for (int k = 0; k < 40; ++k) ref.push_back((centre + 0.03 * feeler::test::uniform3(rng)).template cast<S>());
    }
    const M model(ref);
    check_against_reference(ref, feeler::radius_neighbor_counts(model.cloud(), r), r);
  }
}

TEST_CASE_TEMPLATE("radius_neighbor_counts validates the radius", S, float, double) {
  const Ref<S> ref = {P3<S>(0, 0, 0)};
  for (S bad : {S(0), S(-1), std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity()})
    CHECK_THROWS_WITH_AS(feeler::radius_neighbor_counts(ref, bad), doctest::Contains("radius_m"),
                         feeler::InvalidArgument);
}

TEST_CASE("the kd-tree engine was built against the nanoflann the build asked for") {
#if defined(FEELER_EXPECTED_NANOFLANN_VERSION)
  CHECK(feeler::nano::kVersion == FEELER_EXPECTED_NANOFLANN_VERSION);
#else
  CHECK(feeler::nano::kVersion >= 0x140u);
#endif
}
