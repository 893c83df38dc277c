// radius_thin against an O(n^2) greedy reference: the kept set is exactly the greedy one in input
// order, no two kept points are closer than r, and every cut point has a kept point closer than r.
#include <cmath>
#include <limits>
#include <vector>

#include <doctest/doctest.h>

#include "feeler/cloud.hpp"
#include "support/cloud_fixtures.hpp"
#include "support/draws.hpp"

namespace {

using feeler::test::dist2;
using feeler::test::finite3;
using feeler::test::Ref;

using feeler::test::P3;

/// The thinning laws checked directly on the output, independent of the reference.
template <class S>
void check_laws(const Ref<S>& ref, const feeler::ThinningResult<S>& out, S r) {
  const S r2 = r * r;
  REQUIRE(out.points.size() == out.indices.size());
  std::size_t too_close = 0, not_greedy = 0;
  for (std::size_t a = 0; a < out.points.size(); ++a) {
    CHECK(std::memcmp(out.points[a].data(), ref[out.indices[a]].data(), 3 * sizeof(S)) == 0);
    if (a > 0) CHECK(out.indices[a - 1] < out.indices[a]);  // input order
    for (std::size_t b = 0; b < a; ++b) too_close += dist2(out.points[a], out.points[b]) < r2;
  }
  // Every finite point that was cut has a kept point before it closer than r.
  std::size_t k = 0, cut = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (k < out.indices.size() && out.indices[k] == i) {
      ++k;
      continue;
    }
    if (!finite3(ref[i])) continue;
    ++cut;
    bool covered = false;
    for (std::size_t j = 0; j < k && !covered; ++j) covered = dist2(out.points[j], ref[i]) < r2;
    not_greedy += !covered;
  }
  CHECK(too_close == 0);
  CHECK(not_greedy == 0);
  CHECK(out.counts.outside == cut);
  CHECK(out.counts.kept == out.points.size());
  CHECK(out.counts.input == ref.size());
  CHECK(out.counts.input == out.counts.kept + out.counts.non_finite + out.counts.outside + out.out_of_range);
}

template <class S>
void check_against_reference(const Ref<S>& ref, const feeler::ThinningResult<S>& out, S r) {
  check_laws(ref, out, r);
  CHECK(out.indices == feeler::test::ref_thin(ref, r));
  std::size_t non_finite = 0;
  for (const auto& p : ref) non_finite += !finite3(p);
  CHECK(out.counts.non_finite == non_finite);
  CHECK(out.out_of_range == 0);
}

}  // namespace

TEST_CASE_TEMPLATE("radius_thin equals the O(n^2) greedy reference on seeded clouds", M, FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  for (std::uint64_t seed : {31u, 32u}) {
    CAPTURE(seed);
    const Ref<S> ref = feeler::test::random_cloud<S>(seed, {.n = 1500, .half_extent_m = 0.5});
    const M model(ref);
    for (S r : {S(0.01), S(0.05), S(0.125), S(0.37)}) {
      CAPTURE(r);
      const auto out = feeler::radius_thin(model.cloud(), r);
      check_against_reference(ref, out, r);
      const auto again = feeler::radius_thin(model.cloud(), r);
      CHECK(again.indices == out.indices);
      CHECK(feeler::test::identical(again.points, out.points));
    }
  }
}

TEST_CASE_TEMPLATE("radius_thin on a lattice: points exactly r apart are all kept, closer ones are not", S, float,
                   double) {
  // Spacing 1/8 over [-1, 1]^2 x {0}: with r = 1/8 (binary, exact) every point is exactly r from its
  // neighbours, and "closer than r" is strict, so all are kept; with r slightly above, a checkerboard.
  Ref<S> ref;
  for (int i = -8; i <= 8; ++i)
    for (int j = -8; j <= 8; ++j) ref.push_back(P3<S>(S(i) / 8, S(j) / 8, 0));
  const auto all = feeler::radius_thin(ref, S(0.125));
  CHECK(all.points.size() == ref.size());
  check_against_reference(ref, all, S(0.125));
  const auto sparse = feeler::radius_thin(ref, std::nextafter(S(0.125), S(1)));
  check_against_reference(ref, sparse, std::nextafter(S(0.125), S(1)));
  CHECK(sparse.points.size() < ref.size());
}

TEST_CASE_TEMPLATE("radius_thin on empty, single, all-NaN, Inf, duplicate and huge-coordinate clouds", M,
                   FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  const S r = S(0.01);
  {
    const M empty(Ref<S>{});
    const auto out = feeler::radius_thin(empty.cloud(), r);
    CHECK(out.points.empty());
    CHECK(out.counts.input == 0);
  }
  {
    const Ref<S> ref = {P3<S>(1, 2, 3)};
    const M single(ref);
    check_against_reference(ref, feeler::radius_thin(single.cloud(), r), r);
  }
  {
    const Ref<S> ref(64, P3<S>(nan, 0, nan));
    const M all_nan(ref);
    const auto out = feeler::radius_thin(all_nan.cloud(), r);
    CHECK(out.points.empty());
    CHECK(out.counts.non_finite == 64);
  }
  {
    const Ref<S> ref = {P3<S>(inf, 0, 0),      P3<S>(0, 0, 0),       P3<S>(0, -inf, 0),
                        P3<S>(S(0.005), 0, 0), P3<S>(S(0.02), 0, 0), P3<S>(0, 0, nan)};
    const M model(ref);
    const auto out = feeler::radius_thin(model.cloud(), r);
    CHECK(out.indices == std::vector<std::uint32_t>{1, 4});
    check_against_reference(ref, out, r);
  }
  {
    // Duplicates: only the first copy survives.
    Ref<S> ref = feeler::test::random_cloud<S>(41, {.n = 200, .nan_share = 0, .inf_share = 0, .duplicate_share = 0});
    for (std::size_t i = 0; i < 200; ++i) ref.push_back(ref[i]);
    const M model(ref);
    const auto out = feeler::radius_thin(model.cloud(), r);
    check_against_reference(ref, out, r);
    for (auto i : out.indices) CHECK(i < 200);
  }
  {
    // Far from the origin: +-1e5 m in double (1 mm radius), +-1e3 m in float (float spacing there is 61 um).
    const double far = std::is_same_v<S, double> ? 1e5 : 1e3;
    const S rr = std::is_same_v<S, double> ? S(1e-3) : S(0.01);
    Ref<S> ref;
    feeler::test::Rng rng{43};
    for (int c = 0; c < 20; ++c) {
      const Eigen::Vector3d centre = feeler::test::uniform3(rng, -far, far);
      for (int k = 0; k < 30; ++k)
        ref.push_back((centre + 3.0 * double(rr) * feeler::test::uniform3(rng)).template cast<S>());
    }
    const M model(ref);
    check_against_reference(ref, feeler::radius_thin(model.cloud(), rr), rr);
  }
}

TEST_CASE_TEMPLATE("radius_thin is exact where a grid of cell 1/r rounds narrower than r", S, float, double) {
  // Regression: cells were keyed by floor(x * fl(1/r)). Where fl(1/r) rounds up, the cell [0, 1) is
  // narrower than r, so q = -tiny (cell -1) and p = first value of cell 1 are closer than r yet two
  // cells apart, and both were kept. Search radii for such pairs and require only q to survive.
  int cases = 0;
  S r = S(0.001525);  // where float has such radii (found by this very search)
  for (int step = 0; step < 20000 && cases < 20; ++step, r = std::nextafter(r, S(1))) {
    const S inv = S(1) / r;
    S p = r;
    for (int down = 0; down < 64 && std::floor(std::nextafter(p, S(0)) * inv) >= 1; ++down) p = std::nextafter(p, S(0));
    if (!(std::floor(p * inv) >= 1)) continue;
    const S q = -std::numeric_limits<S>::denorm_min();
    if (!((p - q) * (p - q) < r * r)) continue;
    ++cases;
    const Ref<S> ref = {P3<S>(q, 0, 0), P3<S>(p, 0, 0), P3<S>(0, q, 0), P3<S>(0, p, 0)};
    const auto out = feeler::radius_thin(ref, r);
    CAPTURE(r);
    CHECK(out.indices == std::vector<std::uint32_t>{0});
    check_laws(ref, out, r);
  }
  MESSAGE(cases << " adversarial radii checked");
  if constexpr (std::is_same_v<S, float>) CHECK(cases > 0);  // the search must find some, or it tests nothing
}

TEST_CASE_TEMPLATE("radius_thin validates the radius", S, float, double) {
  const Ref<S> ref = {P3<S>(0, 0, 0)};
  for (S bad : {S(0), S(-1), std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity()})
    CHECK_THROWS_WITH_AS(feeler::radius_thin(ref, bad), doctest::Contains("radius_m"), feeler::InvalidArgument);
}
