// The k-th smallest of many values without ordering them all: a histogram of equal-width buckets between the
// least and the greatest value finds the bucket that holds it, and std::nth_element orders that bucket alone.
// The bucket of a value is a monotone function of it (each rounding is), so every value in a lower bucket is
// below every value in a higher one: the answer equals the value std::nth_element would put at k (a zero may
// come back with the other sign, as nth_element itself may give either of two equal values).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "feeler/core/check.hpp"

namespace feeler {

/// The k-th smallest of `values` (0 for the least), which must be finite; `values` is left as it is. `scratch`
/// is the caller's buffer, kept from call to call, and must not hold `values`. Few values, or a range of values
/// too narrow or too wide for buckets, go to std::nth_element over all of them.
inline double kth_smallest(std::span<const double> values, std::size_t k, std::vector<double>& scratch) {
  FEELER_CHECK(k < values.size(), "kth_smallest", "k must be less than the number of values");
  const std::less<const double*> before;  // (a total order on any two pointers, as `<` is not)
  FEELER_CHECK(scratch.empty() || !before(values.data(), scratch.data() + scratch.size()) ||
                   !before(scratch.data(), values.data() + values.size()),
               "kth_smallest", "scratch must be another buffer than values");
  constexpr std::size_t kBuckets = 1024;
  double lo = values[0], hi = values[0];
  bool finite = true;
  for (double v : values) lo = std::min(lo, v), hi = std::max(hi, v), finite &= std::isfinite(v);
  FEELER_CHECK(finite, "kth_smallest", "every value must be finite");
  const double scale = static_cast<double>(kBuckets) / (hi - lo);
  scratch.clear();
  // Equal ends give an infinite scale; a range that overflows, 0; one of subnormal width, an infinite one.
  if (values.size() < 4 * kBuckets || !(std::isfinite(scale) && scale > 0)) {
    scratch.assign(values.begin(), values.end());
  } else {
    const auto bucket = [&](double v) {
      return std::min(kBuckets - 1, static_cast<std::size_t>((v - lo) * scale));  // v - lo >= 0
    };
    std::array<std::size_t, kBuckets> count{};
    for (double v : values) ++count[bucket(v)];
    std::size_t b = 0;
    for (; k >= count[b]; ++b) k -= count[b];  // ends: the counts add up to more than k
    scratch.reserve(count[b]);
    for (double v : values)
      if (bucket(v) == b) scratch.push_back(v);
  }
  std::nth_element(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(k), scratch.end());
  return scratch[k];
}

}  // namespace feeler
