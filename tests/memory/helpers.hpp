// Shared fixtures for the memory tests: seeded descriptors from a tiny local generator.
#pragma once

#include <cstdint>
#include <feeler/core/random.hpp>
#include <vector>

namespace feeler::test {

using SplitMix = feeler::SplitMix64;  // seeded, portable (core/random.hpp)

inline std::vector<float> random_descriptor(SplitMix& g, std::size_t dim) {
  std::vector<float> d(dim);
  for (float& v : d) v = g.uniformf();
  return d;
}

/// Values on the grid {0, 1/4, ..., 1}: distances tie exactly and often.
inline std::vector<float> grid_descriptor(SplitMix& g, std::size_t dim) {
  std::vector<float> d(dim);
  for (float& v : d) v = static_cast<float>(g.below(5)) * 0.25f;
  return d;
}

/// A constant descriptor of dimension 4: under L1 two of them are as far apart as their constants.
inline std::vector<float> c4(float v) { return std::vector<float>(4, v); }

}  // namespace feeler::test
