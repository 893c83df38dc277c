// A small direct-mapped cache of the voxels a frame touched last, each with a payload (a running
// sum, a brick's bits), in front of a VoxelTable. A depth frame keeps coming back to the voxels
// of the pixel before and of the row above: most points find theirs here, in L1, and only a
// miss probes the big table. Written by hand: no library has this for integer voxel keys.
#pragma once

#include <cstddef>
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

  struct Entry {                 // key and index first: BlockLookup reads them as one 16-byte row
    VoxelKey key = empty_key();  ///< never a real key: voxel_key stays 127 inside the int32 range
    std::uint32_t index = npos;  ///< the key's dense index in the table (or npos: not in it)
    Payload payload{};
  };

  /// A linear hash: neighbouring voxels land in different entries (x + 31 y + 127 z measured
  /// among the best on Kinect frames), and four lanes of it cost a few SSE2 shifts.
  static std::uint32_t slot(const VoxelKey& k) {
    return (static_cast<std::uint32_t>(k.x) + 31u * static_cast<std::uint32_t>(k.y) +
            127u * static_cast<std::uint32_t>(k.z)) &
           (capacity - 1);
  }
#if FEELER_POINT_BLOCKS
  /// slot() of each lane: 31 y = (y << 5) - y and 127 z = (z << 7) - z (SSE2 has no 32-bit
  /// multiply), with the same wrap-around as the unsigned scalar form.
  FEELER_ALWAYS_INLINE static __m128i slots(__m128i kx, __m128i ky, __m128i kz) {
    const __m128i y31 = _mm_sub_epi32(_mm_slli_epi32(ky, 5), ky);
    const __m128i z127 = _mm_sub_epi32(_mm_slli_epi32(kz, 7), kz);
    const __m128i h = _mm_add_epi32(_mm_add_epi32(kx, y31), z127);
    return _mm_and_si128(h, _mm_set1_epi32(static_cast<int>(capacity - 1)));
  }

  /// slots() of a block's keys, as plain numbers.
  struct BlockSlots {
    alignas(16) std::uint32_t slot[4];
    explicit BlockSlots(const BlockKeys& k) : BlockSlots(k.kx, k.ky, k.kz) {}
    BlockSlots(__m128i kx, __m128i ky, __m128i kz) {
      _mm_store_si128(reinterpret_cast<__m128i*>(slot), slots(kx, ky, kz));
    }
  };

  /// The entries of a block's four keys, and which of them hold their key already: the four
  /// compares in a handful of SSE2 instructions instead of a dozen scalar ones per lane.
  struct BlockLookup {
    Entry* entry[4];
    // Slots from the truncated lanes, not the keys: the entry address is ready sooner (measured
    // 8% faster on a cropped frame). Points of one voxel on both sides of an integer there
    // (only at exact integers, or in voxel -1 against 0) may use two entries; each holds the
    // full key and flushes to the same voxel, so only the hit rate changes.
    FEELER_ALWAYS_INLINE BlockLookup(Entry* entries, const BlockKeys& k) {
      static_assert(offsetof(Entry, index) == sizeof(VoxelKey), "key and index make one 16-byte row");
      const __m128i s = slots(k.tx, k.ty, k.tz);
      // Two slots per 64-bit move: SSE2 has no single-lane extract.
      const auto s01 = static_cast<std::uint64_t>(_mm_cvtsi128_si64(s));
      const auto s23 = static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(s, s)));
      entry[0] = entries + static_cast<std::uint32_t>(s01), entry[1] = entries + (s01 >> 32);
      entry[2] = entries + static_cast<std::uint32_t>(s23), entry[3] = entries + (s23 >> 32);
    }
    /// Bit j: entry[j] holds lane j's key. Each entry's key and index are one 16-byte row;
    /// transposed, the rows become x, y, z lanes to compare with the block's keys.
    FEELER_ALWAYS_INLINE unsigned hits_of(const BlockKeys& k) const {
      auto row = [&](int j) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(entry[j])); };
      const __m128i r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
      const __m128i x0x1y0y1 = _mm_unpacklo_epi32(r0, r1), x2x3y2y3 = _mm_unpacklo_epi32(r2, r3);
      const __m128i z = _mm_unpacklo_epi64(_mm_unpackhi_epi32(r0, r1), _mm_unpackhi_epi32(r2, r3));
      const __m128i same = _mm_and_si128(_mm_and_si128(_mm_cmpeq_epi32(_mm_unpacklo_epi64(x0x1y0y1, x2x3y2y3), k.kx),
                                                       _mm_cmpeq_epi32(_mm_unpackhi_epi64(x0x1y0y1, x2x3y2y3), k.ky)),
                                         _mm_cmpeq_epi32(z, k.kz));
      return mask_bits(_mm_castsi128_ps(same));
    }
  };
#endif

  /// The entry for slot(key): it holds key when entry.key == key; otherwise the caller evicts it.
  Entry& at(std::uint32_t slot) { return entries_[slot]; }
  Entry* entries() { return entries_.data(); }  ///< entries()[slot] is at(slot)

  /// Gives entry e to key (dense index `index`) with an empty payload. The key and index go in
  /// as one 16-byte store, so that hits_of() reading the row back is forwarded from it.
  static void assign(Entry& e, const VoxelKey& key, std::uint32_t index) {
#if FEELER_POINT_BLOCKS
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&e), _mm_set_epi32(static_cast<int>(index), key.z, key.y, key.x));
    e.payload = Payload{};
#else
    e = {key, index, {}};
#endif
  }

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
