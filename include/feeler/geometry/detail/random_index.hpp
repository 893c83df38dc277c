// Seeded index sampling for RANSAC (paper II.B): raw std::mt19937_64 output (its sequence is fixed
// by the standard) mapped to [0, n) by hand, so the same seed draws the same samples everywhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <span>

namespace feeler::detail {

/// Uniform index in [0, n), n >= 1: Lemire's multiply-shift on 32 random bits, with its
/// rejection step so the result is exactly uniform.
inline std::uint32_t random_index(std::mt19937_64& rng, std::uint32_t n) {
  std::uint64_t m = (rng() >> 32) * n;
  if (static_cast<std::uint32_t>(m) < n) {
    const std::uint32_t threshold = static_cast<std::uint32_t>(-n) % n;
    while (static_cast<std::uint32_t>(m) < threshold) m = (rng() >> 32) * n;
  }
  return static_cast<std::uint32_t>(m >> 32);
}

/// Fills `out` with distinct indices in [0, n), n >= out.size(); rejection is cheap because
/// out.size() (a minimal sample) is tiny next to n.
inline void random_sample(std::mt19937_64& rng, std::uint32_t n, std::span<std::uint32_t> out) {
  for (std::size_t i = 0; i < out.size(); ++i) {
    bool fresh = false;
    while (!fresh) {
      out[i] = random_index(rng, n);
      fresh = true;
      for (std::size_t j = 0; j < i; ++j) fresh = fresh && out[j] != out[i];
    }
  }
}

}  // namespace feeler::detail
