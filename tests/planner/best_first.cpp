// The planner's radix ordering against std::sort with the comparator it replaces.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "feeler/planner/detail/best_first.hpp"
#include "fixtures.hpp"

namespace {
template <class S>
std::vector<std::uint32_t> sorted_reference(const std::vector<S>& scores) {
  std::vector<std::uint32_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return scores[a] != scores[b] ? scores[a] > scores[b] : a < b; });
  return order;
}
}  // namespace

TEST_CASE_TEMPLATE("best_first orders like std::sort by (score desc, position asc)", S, float, double) {
  std::mt19937_64 g(5);
  for (std::size_t n : {0u, 1u, 2u, 17u, 1000u, 30000u}) {
    for (double levels : {0.0, 3.0, 256.0}) {  // 0: continuous; else quantised, so ties abound
      std::vector<S> scores(n);
      for (auto& s : scores) {
        const double u = feeler::test::uniform(g, 0, 1);
        s = S(levels == 0 ? u : std::floor(u * levels) / levels);
      }
      if (n > 3) scores[1] = S(-0.0), scores[2] = S(0), scores[3] = S(1);  // -0 ties with +0
      CAPTURE(n);
      CAPTURE(levels);
      CHECK(feeler::detail::best_first(scores) == sorted_reference(scores));
    }
  }
}

TEST_CASE("best_first refuses negative and NaN scores") {
  CHECK_THROWS_AS(feeler::detail::best_first(std::vector<float>{0.5f, -0.25f}), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::detail::best_first(std::vector<float>{std::nanf("")}), feeler::InvalidArgument);
}
