// A small direct-mapped cache of the voxels a frame touched last, each with a payload (a running
// sum, a brick's bits), in front of a VoxelTable. A depth frame keeps coming back to the voxels
// of the pixel before and of the row above: most points find theirs here, in L1, and only a
// miss probes the big table. Written by hand: no library has this for integer voxel keys.
#pragma once

#include <cstdint>
#include <vector>

#include "feeler/cloud/detail/point_block.hpp"
#include "feeler/cloud/voxel_key.hpp"

namespace feeler::detail {

template <class Payload>
class RecentVoxels {
 public:
  static constexpr std::uint32_t capacity = 512;
  static constexpr std::uint32_t npos = UINT32_MAX;

  struct Entry {
    VoxelKey key = empty_key();  ///< never a real key: voxel_key stays 127 inside the int32 range
    std::uint32_t index = npos;  ///< the key's dense index in the table (or npos: not in it)
    Payload payload{};
  };

  /// A linear hash: neighbouring voxels land in different entries (x + 31 y + 127 z measured
  /// among the best on Kinect frames), and four lanes of it cost a few SSE2 shifts.
  static std::uint32_t slot(const VoxelKey& k) {
    return (static_cast<std::uint32_t>(k.x) + 31u * static_cast<std::uint32_t>(k.y) +
            127u * static_cast<std::uint32_t>(k.z)) & (capacity - 1);
  }
#if FEELER_POINT_BLOCKS
  /// slot() of each lane: 31 y = (y << 5) - y and 127 z = (z << 7) - z (SSE2 has no 32-bit
  /// multiply), with the same wrap-around as the unsigned scalar form.
  struct BlockSlots {
    alignas(16) std::uint32_t slot[4];
    explicit BlockSlots(const BlockKeys& k) : BlockSlots(k.kx, k.ky, k.kz) {}
    BlockSlots(__m128i kx, __m128i ky, __m128i kz) {
      const __m128i y31 = _mm_sub_epi32(_mm_slli_epi32(ky, 5), ky);
      const __m128i z127 = _mm_sub_epi32(_mm_slli_epi32(kz, 7), kz);
      const __m128i h = _mm_add_epi32(_mm_add_epi32(kx, y31), z127);
      _mm_store_si128(reinterpret_cast<__m128i*>(slot), _mm_and_si128(h, _mm_set1_epi32(static_cast<int>(capacity - 1))));
    }
  };
#endif

  /// The entry for slot(key): it holds key when entry.key == key; otherwise the caller evicts it.
  Entry& at(std::uint32_t slot) { return entries_[slot]; }

  /// Empties the cache (its entries are stale once the table behind it changes).
  void reset() {
    for (Entry& e : entries_) e = Entry{};
  }

  /// Calls evict(entry) for every filled entry and empties the cache.
  template <class F>
  void drain(F&& evict) {
    for (Entry& e : entries_) {
      if (!(e.key == empty_key())) evict(e);
      e = Entry{};
    }
  }

 private:
  static constexpr VoxelKey empty_key() { return {INT32_MIN, INT32_MIN, INT32_MIN}; }
  std::vector<Entry> entries_ = std::vector<Entry>(capacity);  // on the heap: owners stay small
};

}  // namespace feeler::detail
