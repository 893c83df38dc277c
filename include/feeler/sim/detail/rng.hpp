// The simulator's seeded generator: feeler's SplitMix64 (every random choice seeded).
#pragma once

#include "feeler/core/random.hpp"

namespace feeler::sim::detail {

using Rng = feeler::SplitMix64;

}  // namespace feeler::sim::detail
