// Which voxels are occupied, as bits in 8 x 8 x 8 bricks (voxel_bricks.hpp) found through a
// recent-brick cache in front of a table: no sums, and a frame's voxels fit in cache. VoxelCounter
// and FrameVoxels mark through it.
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "feeler/cloud/detail/recent_voxels.hpp"
#include "feeler/cloud/detail/voxel_bricks.hpp"
#include "feeler/cloud/point_block.hpp"
#include "feeler/cloud/voxel_key.hpp"
#include "feeler/cloud/voxel_table.hpp"

namespace feeler::detail {

class VoxelBits {
 public:
  /// Forgets every voxel; the masks' memory stays.
  void clear() {
    // The bricks of the last pass; the rest are clear. (min: a failed push_back may have left one without a mask.)
    std::fill_n(masks_.begin(), std::min<std::size_t>(bricks_.size(), masks_.size()), Brick{});
    bricks_.clear();
    recent_.reset();
    last_ = no_brick();
    last_mask_ = nullptr;
  }

  /// Marks voxel `key`; 1 if it was not marked yet.
  FEELER_ALWAYS_INLINE unsigned mark(const VoxelKey& key) {
    const VoxelKey brick = brick_of(key);
    typename Recent::Entry& e = recent_.at(Recent::slot(brick));
    if (!(e.key == brick)) [[unlikely]] {
      const auto [index, inserted] = bricks_.insert(brick);
      if (inserted && index == masks_.size()) masks_.push_back({});
      Recent::assign(e, brick, index);
    }
    last_ = brick;
    last_mask_ = &masks_[e.index];  // valid until the next miss may grow masks_
    return last_mask_->set(bit_of(key));
  }

  /// Marks the lanes `m` (valid keys) of a block; returns how many were new. When they all lie in
  /// the brick marked last, as most blocks do (a brick is 8 voxels wide: dozens of pixels of a row),
  /// their bits are set without a lookup.
  FEELER_ALWAYS_INLINE std::size_t mark_block(const BlockKeys& k, unsigned m) {
    const Int4 bx = k.kx >> 3, by = k.ky >> 3, bz = k.kz >> 3;  // arithmetic shifts: they floor
    const unsigned same = bits(bx == Int4(last_.x) && by == Int4(last_.y) && bz == Int4(last_.z));
    std::int32_t bit[4];
    ((k.kx & 7) | (k.ky & 7) << 3 | (k.kz & 7) << 6).copy_to(bit, simd::stdx::element_aligned);
    std::size_t fresh = 0;
    if ((m & ~same) == 0) [[likely]] {
      Brick& b = *last_mask_;  // m == 0 never reaches it before the first mark: same is then 0 too
      if (m == 0xF)
        return b.set(unsigned(bit[0])) + b.set(unsigned(bit[1])) + b.set(unsigned(bit[2])) + b.set(unsigned(bit[3]));
      for (; m; m &= m - 1) fresh += b.set(unsigned(bit[lowest_lane(m)]));
      return fresh;
    }
    for (; m; m &= m - 1) fresh += mark(k.key(lowest_lane(m)));
    return fresh;
  }

  /// Marks every voxel `other` marked; returns how many were new here. Bits are a set: the result does not
  /// depend on the order of the marks or the merges (the frame pass's workers merge into one).
  std::size_t merge(const VoxelBits& other) {
    std::size_t fresh = 0;
    const std::vector<VoxelKey>& keys = other.bricks_.keys();
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const auto [index, inserted] = bricks_.insert(keys[i]);
      if (inserted && index == masks_.size()) masks_.push_back({});
      Brick& b = masks_[index];
      for (std::size_t w = 0; w < 8; ++w) {
        fresh += static_cast<std::size_t>(std::popcount(other.masks_[i].words[w] & ~b.words[w]));
        b.words[w] |= other.masks_[i].words[w];
      }
    }
    recent_.reset();  // masks_ may have moved
    last_ = no_brick();
    last_mask_ = nullptr;
    return fresh;
  }

 private:
  struct NoPayload {};
  using Recent = RecentVoxels<NoPayload>;
  static constexpr VoxelKey no_brick() { return {INT32_MIN, INT32_MIN, INT32_MIN}; }  // bricks are keys / 8

  VoxelKey last_ = no_brick();  // the brick of the last mark, and its bits
  Brick* last_mask_ = nullptr;

  VoxelTable bricks_;         // brick key -> index into masks_
  std::vector<Brick> masks_;  // kept across passes, cleared brick by brick
  Recent recent_;
};

}  // namespace feeler::detail
