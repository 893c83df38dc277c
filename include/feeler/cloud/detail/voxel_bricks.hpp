// Voxel occupancy as bits: the 8 x 8 x 8 voxels of a brick in 64 bytes, one cache line. Neighbouring
// pixels mostly fall in the same brick, so a full frame's 150,000 voxels cost ~20,000 cache lines
// instead of a table far larger than cache. The background model and the voxel counter share it.
#pragma once

#include <cstdint>

#include "feeler/cloud/voxel_key.hpp"

namespace feeler::detail {

/// 8 x 8 x 8 occupancy bits.
struct Brick {
  std::uint64_t words[8] = {};
  bool test(unsigned bit) const { return (words[bit >> 6] >> (bit & 63)) & 1u; }
  bool set(unsigned bit) {  // true if newly set
    const std::uint64_t m = std::uint64_t{1} << (bit & 63);
    const bool fresh = !(words[bit >> 6] & m);
    words[bit >> 6] |= m;
    return fresh;
  }
};

/// The brick holding voxel k. Arithmetic shift (C++20) floors negative indices too.
inline VoxelKey brick_of(const VoxelKey& k) { return {k.x >> 3, k.y >> 3, k.z >> 3}; }
/// Voxel k's bit in its brick.
inline unsigned bit_of(const VoxelKey& k) {
  return unsigned(k.x & 7) | unsigned(k.y & 7) << 3 | unsigned(k.z & 7) << 6;
}

}  // namespace feeler::detail
