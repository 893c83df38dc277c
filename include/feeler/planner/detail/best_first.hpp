// The planner's one ordering of the scored points: score descending, ties to the smaller position.
// A stable radix sort on the scores' bit patterns (non-negative floats order as their bits), linear
// in the points where the two comparison sorts it replaces were n log n on 40-byte records.
#pragma once

#include <array>
#include <bit>
#include <concepts>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "feeler/core/check.hpp"

namespace feeler::detail {

/// Positions 0..n-1 of `scores` ordered by score descending, equal scores by position ascending: the
/// order of std::sort with that comparator, which is a strict total order. Scores must be >= 0 (the
/// planner's lie in [0, 1]); -0 counts as +0.
template <std::floating_point S>
std::vector<std::uint32_t> best_first(const std::vector<S>& scores) {
  using Key = std::conditional_t<sizeof(S) == 4, std::uint32_t, std::uint64_t>;
  static_assert(sizeof(S) == sizeof(Key), "float or double scores");
  const std::size_t n = scores.size();
  std::vector<Key> keys(n), keys_out(n);
  std::vector<std::uint32_t> order(n), order_out(n);
  constexpr std::size_t kBytes = sizeof(Key);
  std::array<std::array<std::uint32_t, 256>, kBytes> histogram{};
  for (std::size_t i = 0; i < n; ++i) {
    const S v = scores[i] + S(0);  // -0 + 0 = +0
    FEELER_CHECK(v >= 0, "best_first", "scores must be >= 0 and not NaN");
    const Key k = static_cast<Key>(~std::bit_cast<Key>(v));  // the best score gets the smallest key
    keys[i] = k;
    order[i] = static_cast<std::uint32_t>(i);
    for (std::size_t b = 0; b < kBytes; ++b) ++histogram[b][(k >> (8 * b)) & 0xFF];
  }
  // Least significant byte first; each pass is stable, so equal keys keep ascending positions.
  for (std::size_t b = 0; b < kBytes; ++b) {
    auto& counts = histogram[b];
    if (counts[(keys.empty() ? 0 : (keys[0] >> (8 * b)) & 0xFF)] == n) continue;  // one bucket: nothing moves
    std::uint32_t sum = 0;
    for (auto& c : counts) sum += std::exchange(c, sum);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t slot = counts[(keys[i] >> (8 * b)) & 0xFF]++;
      keys_out[slot] = keys[i];
      order_out[slot] = order[i];
    }
    keys.swap(keys_out);
    order.swap(order_out);
  }
  return order;
}

}  // namespace feeler::detail
