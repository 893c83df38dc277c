// A small direct-mapped cache of the voxels a frame touched last, each with a payload (a running
// sum, a brick's bits), in front of a VoxelTable. A depth frame keeps coming back to the voxels
// of the pixel before and of the row above: most points find theirs here, in L1, and only a
// miss probes the big table. Written by hand: no library has this for integer voxel keys.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "feeler/cloud/point_block.hpp"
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
  /// among the best on Kinect frames), and four lanes of it cost a few vector shifts.
  static std::uint32_t slot(const VoxelKey& k) {
    return (static_cast<std::uint32_t>(k.x) + 31u * static_cast<std::uint32_t>(k.y) +
            127u * static_cast<std::uint32_t>(k.z)) &
           (capacity - 1);
  }
  /// slot() of each lane, with the same wrap-around as the unsigned scalar form; the multiplies
  /// by constants compile to shifts and subtracts (SSE2 has no 32-bit multiply).
  FEELER_ALWAYS_INLINE static simd::UInt4 slots(const Int4& kx, const Int4& ky, const Int4& kz) {
    using simd::UInt4;
    using simd::stdx::static_simd_cast;
    const UInt4 h =
        static_simd_cast<UInt4>(kx) + 31u * static_simd_cast<UInt4>(ky) + 127u * static_simd_cast<UInt4>(kz);
    return h & (capacity - 1);
  }

  /// slots() of a block's keys, as plain numbers.
  struct BlockSlots {
    std::uint32_t slot[4];
    explicit BlockSlots(const BlockKeys& k) : BlockSlots(k.kx, k.ky, k.kz) {}
    BlockSlots(const Int4& kx, const Int4& ky, const Int4& kz) {
      slots(kx, ky, kz).copy_to(slot, simd::stdx::element_aligned);
    }
  };

  /// The entries of a block's four keys, and which of them hold their key already: the four
  /// compares in a handful of vector instructions instead of a dozen scalar ones per lane.
  struct BlockLookup {
    Entry* entry[4];
    // Slots from the truncated lanes, not the keys: the entry address is ready sooner (measured
    // 8% faster on a cropped frame). Points of one voxel on both sides of an integer there
    // (only at exact integers, or in voxel -1 against 0) may use two entries; each holds the
    // full key and flushes to the same voxel, so only the hit rate changes.
    FEELER_ALWAYS_INLINE BlockLookup(Entry* entries, const BlockKeys& k) {
      static_assert(offsetof(Entry, index) == sizeof(VoxelKey), "key and index make one 16-byte row");
      std::uint64_t s01, s23;  // two slots per 64-bit move out of the vector register
      simd::pairs(slots(k.tx, k.ty, k.tz), s01, s23);
      entry[0] = entries + static_cast<std::uint32_t>(s01), entry[1] = entries + (s01 >> 32);
      entry[2] = entries + static_cast<std::uint32_t>(s23), entry[3] = entries + (s23 >> 32);
    }
    /// Bit j: entry[j] holds lane j's key. Each entry's key and index are one 16-byte row;
    /// transposed, the rows become x, y, z lanes to compare with the block's keys.
    FEELER_ALWAYS_INLINE unsigned hits_of(const BlockKeys& k) const {
      auto row = [&](int j) { return reinterpret_cast<const unsigned char*>(entry[j]); };
      Int4 x, y, z;
      simd::columns3(row(0), row(1), row(2), row(3), x, y, z);
      return bits(x == k.kx && y == k.ky && z == k.kz);
    }
  };

  /// The entry for slot(key): it holds key when entry.key == key; otherwise the caller evicts it.
  Entry& at(std::uint32_t slot) { return entries_[slot]; }
  Entry* entries() { return entries_.data(); }  ///< entries()[slot] is at(slot)

  /// Gives entry e to key (dense index `index`) with an empty payload. The key and index go in
  /// as one 16-byte store, so that hits_of() reading the row back is forwarded from it.
  static void assign(Entry& e, const VoxelKey& key, std::uint32_t index) {
    const Int4 row([&](auto j) {
      return j == 0 ? key.x : j == 1 ? key.y : j == 2 ? key.z : static_cast<std::int32_t>(index);
    });
    row.copy_to(reinterpret_cast<std::int32_t*>(&e), simd::stdx::element_aligned);
    e.payload = Payload{};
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
