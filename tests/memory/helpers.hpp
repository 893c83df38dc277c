// Shared fixtures for the memory tests: seeded descriptors from a tiny local generator.
#pragma once

#include <cstdint>
#include <vector>

namespace feeler::test {

/// splitmix64: portable, seeded, no standard-library distributions.
struct SplitMix {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  float unit() { return static_cast<float>(next() >> 40) / static_cast<float>(1ull << 24); }  // [0,1)
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
};

inline std::vector<float> random_descriptor(SplitMix& g, std::size_t dim) {
  std::vector<float> d(dim);
  for (float& v : d) v = g.unit();
  return d;
}

/// Values on the grid {0, 1/4, ..., 1}: distances tie exactly and often.
inline std::vector<float> grid_descriptor(SplitMix& g, std::size_t dim) {
  std::vector<float> d(dim);
  for (float& v : d) v = static_cast<float>(g.below(5)) * 0.25f;
  return d;
}

}  // namespace feeler::test
