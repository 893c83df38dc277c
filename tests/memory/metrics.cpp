#include <doctest/doctest.h>

#include <cmath>
#include <feeler/memory/metrics.hpp>
#include <feeler/memory/store.hpp>
#include <vector>

#include "memory/helpers.hpp"

using namespace feeler;

namespace {
// dim 8 as four blocks of two values: the line histogram's N, W, P, rho for two lines.
DescriptorLayout four_blocks(std::size_t per_block = 2) {
  DescriptorLayout l{"test", "v1", 4 * per_block, {}};
  const char* names[] = {"N", "W", "P", "rho"};
  for (std::size_t b = 0; b < 4; ++b) l.blocks.push_back({names[b], b * per_block, per_block, 0.25f, 0.1f});
  return l;
}
}  // namespace

TEST_CASE("weighted L1 matches a hand computation") {
  const std::vector<float> a{0.0f, 0.5f, 1.0f, 0.25f, 0.0f, 0.0f, 0.75f, 1.0f};
  const std::vector<float> b{0.5f, 0.5f, 0.0f, 0.25f, 1.0f, 1.0f, 0.25f, 0.5f};
  // per-block mean |a-b|: N (0.5+0)/2 = 0.25, W (1+0)/2 = 0.5, P (1+1)/2 = 1, rho (0.5+0.5)/2 = 0.5
  const WeightedL1 m(four_blocks(), {.weights = {0.1f, 0.2f, 0.3f, 0.4f}});
  const float expected = 0.1f * 0.25f + 0.2f * 0.5f + 0.3f * 1.0f + 0.4f * 0.5f;  // 0.625
  CHECK(m.distance(a.data(), b.data(), 8) == doctest::Approx(expected).epsilon(1e-6));
  float terms = 0.0f;
  for (std::size_t i = 0; i < 8; ++i) terms += m.term(a[i], b[i], i);
  CHECK(terms == doctest::Approx(m.accumulate(a.data(), b.data(), 8)).epsilon(1e-6));
  // Relative weights are normalised: 1, 2, 3, 4 is the same metric.
  const WeightedL1 relative(four_blocks(), {.weights = {1, 2, 3, 4}});
  CHECK(relative.distance(a.data(), b.data(), 8) == doctest::Approx(expected).epsilon(1e-6));
  // Without weights the layout's own (equal here) apply.
  CHECK(WeightedL1(four_blocks()).distance(a.data(), b.data(), 8) == doctest::Approx(0.5625));
  const DescriptorLayout plain = DescriptorLayout::plain(8);
  CHECK(L1(plain).distance(a.data(), b.data(), 8) == doctest::Approx((0.5 + 1 + 2 + 1) / 8.0));
  CHECK(L2(plain).distance(a.data(), b.data(), 8) ==
        doctest::Approx(std::sqrt((0.25 + 1 + 1 + 1 + 0.25 + 0.25) / 8.0)));
}

TEST_CASE("the paper's weighted L1 over the line histogram's blocks is the sum of per-line means") {
  // 14 lines: d = sum_m w_m (1/14) sum_l |a_ml - b_ml|, built from the per-value weights.
  const DescriptorLayout l = four_blocks(14);
  const WeightedL1 m(l, {.weights = {0.4f, 0.1f, 0.3f, 0.2f}});
  test::SplitMix g{3};
  for (int t = 0; t < 100; ++t) {
    const auto a = test::random_descriptor(g, 56), b = test::random_descriptor(g, 56);
    double ref = 0;
    const double w[] = {0.4, 0.1, 0.3, 0.2};
    for (std::size_t i = 0; i < 56; ++i) ref += w[i / 14] / 14.0 * std::fabs(double(a[i]) - b[i]);
    REQUIRE(m.distance(a.data(), b.data(), 56) == doctest::Approx(ref).epsilon(1e-5));
  }
}

TEST_CASE("scaled L1 divides each value by 1.4826 x the MAD of the records, floored by the nominal scale") {
  // Two blocks: "metres" with values around 10 +- 2 m, "ratios" around 0.5 +- 0.01 (nominal scale 0.1).
  DescriptorLayout l{"mixed", "v1", 2, {{"metres", 0, 1, 1.0f, 0.5f}, {"ratios", 1, 1, 1.0f, 0.1f}}};
  ScaledL1 m(l);
  // Unfitted: the nominal scales.
  CHECK(m.scales()[0] == 0.5f);
  CHECK(m.scales()[1] == 0.1f);
  const std::vector<std::vector<float>> rows{{8, 0.49f}, {9, 0.5f}, {10, 0.5f}, {11, 0.5f}, {14, 0.51f}};
  std::vector<const float*> ptr;
  for (const auto& r : rows) ptr.push_back(r.data());
  m.fit(ptr);
  // metres: median 10, deviations 2 1 0 1 4 -> MAD 1 -> 1.4826. ratios: MAD 0 (in float: 0.5 - 0.5) -> floor 0.05.
  CHECK(m.scales()[0] == doctest::Approx(1.4826f));
  CHECK(m.scales()[1] == doctest::Approx(0.05f));
  const std::vector<float> a{10, 0.5f}, b{11.4826f, 0.55f};
  // (1/2) * (1.4826 / 1.4826) + (1/2) * (0.05 / 0.05) = 1
  CHECK(m.distance(a.data(), b.data(), 2) == doctest::Approx(1.0).epsilon(1e-5));
  // Order of the rows does not matter (exact order statistics).
  ScaledL1 again(l);
  std::reverse(ptr.begin(), ptr.end());
  again.fit(ptr);
  CHECK(again.scales()[0] == m.scales()[0]);
  CHECK(again.scales()[1] == m.scales()[1]);
  // One row is not enough to fit: the nominal scales again.
  again.fit(std::span<const float* const>(ptr.data(), 1));
  CHECK(again.scales()[0] == 0.5f);
}

TEST_CASE("metric settings are validated") {
  CHECK_THROWS_AS(WeightedL1(four_blocks(), {.weights = {0.5f, 0.5f, 0.5f}}), InvalidArgument);  // 3 for 4 blocks
  CHECK_THROWS_AS(WeightedL1(four_blocks(), {.weights = {-0.5f, 0.5f, 0.5f, 0.5f}}), InvalidArgument);
  CHECK_THROWS_AS(WeightedL1(four_blocks(), {.weights = {0, 0, 0, 0}}), InvalidArgument);
  CHECK_THROWS_AS(WeightedL1(four_blocks(), {.weights = {NAN, 1, 1, 1}}), InvalidArgument);
  CHECK_THROWS_AS(ScaledL1(four_blocks(), {.min_scale_fraction = 0}), InvalidArgument);
  CHECK_THROWS_AS(L2(DescriptorLayout::plain(0)), InvalidArgument);
  CHECK_NOTHROW(WeightedL1(four_blocks(14), {.weights = {1.0f, 0.0f, 0.0f, 0.0f}}));
  CHECK_NOTHROW(L1(DescriptorLayout::plain(37)));  // any dimension
}

TEST_CASE_TEMPLATE("metric distances are symmetric, zero on the diagonal, finite on wide values", M, WeightedL1,
                   ScaledL1, L1, L2) {
  const std::size_t dim = 37;
  const M m(DescriptorLayout::plain(dim));
  test::SplitMix g{7};
  for (int t = 0; t < 2000; ++t) {
    std::vector<float> a(dim), b(dim);
    for (std::size_t i = 0; i < dim; ++i) a[i] = -5.0f + 205.0f * g.uniformf(), b[i] = -5.0f + 205.0f * g.uniformf();
    const float d = m.distance(a.data(), b.data(), dim);
    REQUIRE(d >= 0.0f);
    REQUIRE(std::isfinite(d));
    REQUIRE(m.distance(a.data(), a.data(), dim) == 0.0f);
    REQUIRE(d == m.distance(b.data(), a.data(), dim));
  }
  // The largest descriptors the memory accepts stay finite.
  const std::vector<float> lo(dim, -kMaxDescriptorMagnitude), hi(dim, kMaxDescriptorMagnitude);
  CHECK(std::isfinite(m.distance(lo.data(), hi.data(), dim)));
}

TEST_CASE_TEMPLATE("paired accumulation is bit-identical to single accumulation", M, WeightedL1, ScaledL1, L1, L2) {
  test::SplitMix g{8};
  for (std::size_t dim : {1u, 4u, 7u, 8u, 12u, 37u, 56u, 60u}) {
    const M m(DescriptorLayout::plain(dim));
    for (int t = 0; t < 50; ++t) {
      const auto q = test::random_descriptor(g, dim), a = test::random_descriptor(g, dim),
                 b = test::random_descriptor(g, dim);
      float r0 = -1.0f, r1 = -1.0f;
      m.accumulate_pair(q.data(), a.data(), b.data(), dim, r0, r1);
      REQUIRE(r0 == m.accumulate(q.data(), a.data(), dim));
      REQUIRE(r1 == m.accumulate(q.data(), b.data(), dim));
    }
  }
}
