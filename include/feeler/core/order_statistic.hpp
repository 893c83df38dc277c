// The k-th smallest of many values without ordering them all: a histogram of equal-width buckets between the
// least and the greatest value finds the bucket that holds it, and std::nth_element orders that bucket alone.
// The bucket of a value is a monotone function of it (each rounding is), so every value in a lower bucket is at
// most every value in a higher one: the answer is the value std::nth_element would put at k, exactly.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "feeler/core/check.hpp"

namespace feeler {

/// The k-th smallest of `values` (0 for the least), which must be finite; `values` is left as it is. `scratch`
/// is the caller's buffer, kept from call to call. Few values, or all in one bucket, go to std::nth_element.
inline double kth_smallest(std::span<const double> values, std::size_t k, std::vector<double>& scratch) {
  FEELER_CHECK(k < values.size(), "kth_smallest", "k must be less than the number of values");
  constexpr std::size_t kBuckets = 1024;
  double lo = values[0], hi = values[0];
  bool finite = true;
  for (double v : values) lo = std::min(lo, v), hi = std::max(hi, v), finite &= std::isfinite(v);
  FEELER_CHECK(finite, "kth_smallest", "every value must be finite");
  const double scale = static_cast<double>(kBuckets) / (hi - lo);
  scratch.clear();
  if (values.size() < 4 * kBuckets || !(std::isfinite(scale) && scale > 0)) {  // (!: also NaN from equal ends)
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
