#include <doctest/doctest.h>

#include <feeler/memory/metrics.hpp>
#include <vector>

#include "memory/helpers.hpp"

using namespace feeler;

TEST_CASE("weighted L1 matches a hand computation") {
  // dim 8 = 2 lines: blocks N = [0,1], W = [2,3], P = [4,5], rho = [6,7].
  const std::vector<float> a{0.0f, 0.5f, 1.0f, 0.25f, 0.0f, 0.0f, 0.75f, 1.0f};
  const std::vector<float> b{0.5f, 0.5f, 0.0f, 0.25f, 1.0f, 1.0f, 0.25f, 0.5f};
  // per-block mean |a-b|: N (0.5+0)/2 = 0.25, W (1+0)/2 = 0.5, P (1+1)/2 = 1, rho (0.5+0.5)/2 = 0.5
  const WeightedL1 m(8, {.weights = {.n = 0.1f, .w = 0.2f, .p = 0.3f, .rho = 0.4f}});
  const float expected = 0.1f * 0.25f + 0.2f * 0.5f + 0.3f * 1.0f + 0.4f * 0.5f;  // 0.625
  CHECK(m.distance(a.data(), b.data(), 8) == doctest::Approx(expected).epsilon(1e-6));
  float terms = 0.0f;
  for (std::size_t i = 0; i < 8; ++i) terms += m.term(a[i], b[i], i);
  CHECK(terms == doctest::Approx(m.accumulate(a.data(), b.data(), 8)).epsilon(1e-6));
  CHECK(L1(8).distance(a.data(), b.data(), 8) == doctest::Approx((0.5 + 1 + 2 + 1) / 8.0));
  CHECK(L2(8).distance(a.data(), b.data(), 8) == doctest::Approx(std::sqrt((0.25 + 1 + 1 + 1 + 0.25 + 0.25) / 8.0)));
}

TEST_CASE("metric weights are validated") {
  CHECK_THROWS_AS(WeightedL1(8, {.weights = {.n = 0.5f, .w = 0.5f, .p = 0.5f, .rho = 0.0f}}), InvalidArgument);
  CHECK_THROWS_AS(WeightedL1(8, {.weights = {.n = -0.5f, .w = 0.5f, .p = 0.5f, .rho = 0.5f}}), InvalidArgument);
  CHECK_THROWS_AS(WeightedL1(6), InvalidArgument);  // not a multiple of 4
  CHECK_THROWS_AS(L2(0), InvalidArgument);
  CHECK_NOTHROW(WeightedL1(56, {.weights = {.n = 1.0f, .w = 0.0f, .p = 0.0f, .rho = 0.0f}}));
}

TEST_CASE_TEMPLATE("metric distances stay in [0,1] and reach both ends", M, WeightedL1, L1, L2) {
  const std::size_t dim = 56;
  const M m(dim);
  const std::vector<float> zeros(dim, 0.0f), ones(dim, 1.0f);
  CHECK(m.distance(zeros.data(), zeros.data(), dim) == 0.0f);
  CHECK(m.distance(zeros.data(), ones.data(), dim) == doctest::Approx(1.0f));
  test::SplitMix g{7};
  for (int t = 0; t < 2000; ++t) {
    const auto a = test::random_descriptor(g, dim), b = test::random_descriptor(g, dim);
    const float d = m.distance(a.data(), b.data(), dim);
    REQUIRE(d >= 0.0f);
    REQUIRE(d <= 1.0f);
    REQUIRE(m.distance(a.data(), a.data(), dim) == 0.0f);
    REQUIRE(d == m.distance(b.data(), a.data(), dim));
  }
}

TEST_CASE_TEMPLATE("paired accumulation is bit-identical to single accumulation", M, WeightedL1, L1, L2) {
  test::SplitMix g{8};
  for (std::size_t dim : {4u, 8u, 12u, 56u, 60u}) {
    const M m(dim);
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
