// Shared fixtures for the planner tests: seeded random clouds without library randomness.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "feeler/cloud/traits.hpp"

namespace feeler::test {

/// Uniform in [lo, hi) from the raw 64-bit output (portable, unlike std distributions).
inline double uniform(std::mt19937_64& g, double lo, double hi) {
  return lo + (hi - lo) * (double(g() >> 11) * (1.0 / 9007199254740992.0));
}

/// A bush-like blob: points scattered in a box in front of the antenna, denser near the base.
template <class S>
Cloud<S> random_bush(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  Cloud<S> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double h = 0.4 * uniform(g, 0, 1) * uniform(g, 0, 1);  // more points low
    // z before x, the order g++ evaluated the arguments in: one bush under both compilers.
    const double z = uniform(g, 0.45, 0.75);
    const double x = uniform(g, -0.25, 0.25);
    out.emplace_back(S(x), S(0.3 - h), S(z));
  }
  return out;
}

/// Fisher-Yates with the raw generator: a seeded permutation of 0..n-1.
inline std::vector<std::size_t> permutation(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<std::size_t> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = i;
  for (std::size_t i = n; i > 1; --i) std::swap(p[i - 1], p[g() % i]);
  return p;
}

}  // namespace feeler::test
