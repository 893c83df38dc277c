// core/order_statistic.hpp: kth_smallest against std::nth_element over a full copy, on values that fill the
// buckets evenly, that crowd one bucket, that sit on the buckets' edges, and that repeat.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include <doctest/doctest.h>

#include "feeler/core/order_statistic.hpp"
#include "feeler/core/random.hpp"

namespace {

double reference(std::vector<double> v, std::size_t k) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Every rank of a small list and a spread of ranks of a long one, compared bit for bit (0.0 and -0.0 compare equal:
// either may stand at k).
void check_all_ranks(const std::vector<double>& v) {
  std::vector<double> scratch;
  const std::size_t step = v.size() < 64 ? 1 : v.size() / 61;
  for (std::size_t k = 0; k < v.size(); k += step) {
    CAPTURE(k);
    CHECK(feeler::kth_smallest(v, k, scratch) == reference(v, k));
  }
  CHECK(feeler::kth_smallest(v, v.size() - 1, scratch) == *std::max_element(v.begin(), v.end()));
}

}  // namespace

TEST_CASE("kth_smallest is the value nth_element puts at k") {
  feeler::SplitMix64 g{7};
  for (std::size_t n : {1u, 2u, 3u, 100u, 4095u, 4096u, 5000u, 50000u}) {
    CAPTURE(n);
    std::vector<double> uniform(n), skewed(n), repeated(n);
    for (std::size_t i = 0; i < n; ++i) {
      uniform[i] = g.uniform(-0.75, 0.75);
      skewed[i] = std::pow(g.uniform(), 8.0);  // most values in the lowest bucket
      repeated[i] = std::floor(g.uniform(0, 5));
    }
    check_all_ranks(uniform);
    check_all_ranks(skewed);
    check_all_ranks(repeated);
  }
}

TEST_CASE("kth_smallest on values at the buckets' edges, far outliers, equal values and signed zeros") {
  std::vector<double> edges;  // multiples of the bucket width from 0 to 1: each on a boundary, or a rounding off
  for (int i = 0; i <= 1024; ++i)
    for (int r = 0; r < 5; ++r) edges.push_back(static_cast<double>(i) / 1024.0);
  for (double e : std::vector<double>(edges)) edges.push_back(std::nextafter(e, 2.0));
  check_all_ranks(edges);

  std::vector<double> outlier(6000, 0.5);
  for (std::size_t i = 0; i < outlier.size(); ++i) outlier[i] += 1e-9 * static_cast<double>(i % 97);
  outlier.push_back(1e300), outlier.push_back(-1e300);  // one bucket holds all but two values
  check_all_ranks(outlier);
  outlier.back() = -1e200;  // all but one
  check_all_ranks(outlier);
  const double huge = std::numeric_limits<double>::max();
  outlier.back() = -huge, outlier.push_back(huge);  // the range overflows: no buckets (a scale of 0)
  check_all_ranks(outlier);

  const double tiny = std::numeric_limits<double>::denorm_min();
  std::vector<double> narrow(5000);  // a range of subnormal width: no buckets (an infinite scale)
  for (std::size_t i = 0; i < narrow.size(); ++i) narrow[i] = static_cast<double>(i % 7) * tiny;
  check_all_ranks(narrow);
  std::vector<double> just_wide(5000);  // just wide enough for buckets: a scale near the largest double
  for (std::size_t i = 0; i < just_wide.size(); ++i) just_wide[i] = static_cast<double>(i % 11) * 1e-306;
  check_all_ranks(just_wide);

  check_all_ranks(std::vector<double>(5000, 3.25));  // no range at all
  std::vector<double> zeros(5000);
  for (std::size_t i = 0; i < zeros.size(); ++i) zeros[i] = i % 3 ? 0.0 : -0.0;
  zeros.push_back(1.0), zeros.push_back(-1.0);
  check_all_ranks(zeros);
}

TEST_CASE("kth_smallest refuses a rank past the end and values that are not finite") {
  std::vector<double> scratch;
  const std::vector<double> three{1, 2, 3};
  CHECK_THROWS_AS(feeler::kth_smallest(three, 3, scratch), std::invalid_argument);
  CHECK_THROWS_AS(feeler::kth_smallest(std::vector<double>{}, 0, scratch), std::invalid_argument);
  std::vector<double> bad(5000, 1.0);
  bad[4000] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(feeler::kth_smallest(bad, 10, scratch), std::invalid_argument);
  bad[4000] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(feeler::kth_smallest(bad, 10, scratch), std::invalid_argument);
  scratch.assign(5000, 1.0);  // values that live in scratch would be overwritten as they are read
  CHECK_THROWS_AS(feeler::kth_smallest(std::span<const double>(scratch).subspan(100, 50), 3, scratch),
                  std::invalid_argument);
  CHECK(feeler::kth_smallest(three, 1, scratch) == 2.0);
}
