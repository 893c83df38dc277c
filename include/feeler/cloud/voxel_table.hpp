// Open-addressing hash table from VoxelKey to a dense index (0, 1, 2, ... in insertion order),
// reusable across frames without reallocating. Written by hand because the hot loop needs
// inline keys, linear probing and an O(voxels) clear, which std::unordered_map has not.
// Public: the voxel grid, the radius searches, the background model and the planner's spacing share it.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "feeler/cloud/voxel_key.hpp"

namespace feeler {

class VoxelTable {
 public:
  static constexpr std::uint32_t npos = UINT32_MAX;

  std::uint32_t size() const { return static_cast<std::uint32_t>(keys_.size()); }
  const std::vector<VoxelKey>& keys() const { return keys_; }  ///< by dense index

  /// Dense index of key, inserting it with the next index if absent; second = inserted.
  std::pair<std::uint32_t, bool> insert(const VoxelKey& key) {
    if ((keys_.size() + 1) * 2 > slots_.size()) grow();
    std::size_t s = key.hash() & mask_;
    for (; occupied(s); s = (s + 1) & mask_) {
      if (slots_[s].key == key) return {slots_[s].index, false};
    }
    const std::uint32_t index = size();
    slots_[s] = {key, index};  // a store only: no wait for a slot line the frame pushed out of cache
    occupied_[s >> 6] |= std::uint64_t{1} << (s & 63);
    keys_.push_back(key);
    slot_of_.push_back(static_cast<std::uint32_t>(s));
    return {index, true};
  }

  std::uint32_t find(const VoxelKey& key) const {
    if (slots_.empty()) return npos;
    for (std::size_t s = key.hash() & mask_; occupied(s); s = (s + 1) & mask_) {
      if (slots_[s].key == key) return slots_[s].index;
    }
    return npos;
  }

  /// Empties the table in O(entries), keeping its capacity for the next frame.
  void clear() {
    for (std::uint32_t s : slot_of_) occupied_[s >> 6] = 0;
    keys_.clear();
    slot_of_.clear();
  }

  void reserve(std::size_t entries) {
    while (slots_.size() < entries * 2) grow();
  }

 private:
  struct Slot {
    VoxelKey key;
    std::uint32_t index = 0;
  };

  // One bit per slot, 1/128 of the slots' size: it stays in cache, so a new key (most probes
  // in a frame) is placed without reading its slot.
  bool occupied(std::size_t s) const { return (occupied_[s >> 6] >> (s & 63)) & 1; }

  void grow() {
    const std::size_t capacity = slots_.empty() ? 1024 : slots_.size() * 2;
    slots_.assign(capacity, Slot{});
    occupied_.assign(capacity / 64, 0);
    mask_ = capacity - 1;
    for (std::uint32_t i = 0; i < keys_.size(); ++i) {
      std::size_t s = keys_[i].hash() & mask_;
      while (occupied(s)) s = (s + 1) & mask_;
      slots_[s] = {keys_[i], i};
      occupied_[s >> 6] |= std::uint64_t{1} << (s & 63);
      slot_of_[i] = static_cast<std::uint32_t>(s);
    }
  }

  std::vector<Slot> slots_;
  std::vector<std::uint64_t> occupied_;  // bit s: slot s holds a key
  std::vector<VoxelKey> keys_;           // dense index -> key
  std::vector<std::uint32_t> slot_of_;   // dense index -> slot, for the cheap clear
  std::size_t mask_ = 0;
};

}  // namespace feeler
