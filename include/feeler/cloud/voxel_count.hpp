// How many voxels a cloud occupies, without their centroids (paper II.G: the gist is a voxel count over a
// point count). The same partition as VoxelGrid (voxel_key, the same leaf), kept as one bit per voxel in
// 8 x 8 x 8 bricks: no sums to add, and a frame's voxels fit in cache. Buffers are reused across frames.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "feeler/cloud/detail/point_block.hpp"
#include "feeler/cloud/detail/recent_voxels.hpp"
#include "feeler/cloud/detail/voxel_bricks.hpp"
#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/for_each_point.hpp"
#include "feeler/cloud/voxel_key.hpp"
#include "feeler/cloud/voxel_table.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

struct VoxelCount {
  std::size_t voxels = 0;        ///< occupied voxels: VoxelGrid's centroids().size() for the same cloud
  FilterCounts counts;           ///< as VoxelResult::counts: kept = points that reached a voxel
  std::size_t out_of_range = 0;  ///< finite points whose voxel index overflows 32 bits (dropped)
};

/// Counts occupied voxels of leaf_size_m. Keep one per pipeline so its memory is reused frame to frame.
template <std::floating_point S = float>
class VoxelCounter {
 public:
  struct Settings {
    S leaf_size_m = S(0.01);  ///< paper II.C: 1 cm
  };

  VoxelCounter() : VoxelCounter(Settings{}) {}
  explicit VoxelCounter(const Settings& settings) : settings_(settings) {
    FEELER_CHECK(std::isfinite(settings.leaf_size_m) && settings.leaf_size_m > 0, "VoxelCounter::Settings",
                 "leaf_size_m must be finite and > 0");
    inverse_leaf_ = S(1) / settings.leaf_size_m;
  }

  const Settings& settings() const { return settings_; }

  /// The voxels holding finite points of `cloud` inside `region`.
  template <PointCloud C, class R = Everywhere>
  requires std::same_as<scalar_t<C>, S> && Region<R, S> VoxelCount count(const C& cloud, const R& region = {}) {
    // The bricks of the last call; the rest are clear. (min: a failed push_back may have left one without a mask.)
    std::fill_n(masks_.begin(), std::min<std::size_t>(bricks_.size(), masks_.size()), detail::Brick{});
    bricks_.clear();
    recent_.reset();
    VoxelCount out;
    // A voxel's brick is found through the recent-brick cache, and a miss through the table.
    auto mark = [&](const VoxelKey& key) FEELER_ALWAYS_INLINE {
      const VoxelKey brick = detail::brick_of(key);
      typename Recent::Entry& e = recent_.at(Recent::slot(brick));
      if (!(e.key == brick)) [[unlikely]] {
        const auto [index, inserted] = bricks_.insert(brick);
        if (inserted && index == masks_.size()) masks_.push_back({});
        Recent::assign(e, brick, index);
      }
      out.voxels += masks_[e.index].set(detail::bit_of(key));
    };
    detail::RegionScan<R, S> scan(region);
    if constexpr (detail::BlockCloud<C>) {
      const float inverse_leaf = inverse_leaf_;
      detail::for_each_block(cloud, [&](std::size_t, const detail::PointBlock& b, unsigned lanes) FEELER_ALWAYS_INLINE {
        unsigned m = scan.inside(b, lanes);
        if (!m) return;
        const detail::BlockKeys keys(b, inverse_leaf);
        out.out_of_range += static_cast<std::size_t>(std::popcount(m & ~keys.valid));
        for (m &= keys.valid; m; m &= m - 1) mark(keys.key(detail::lowest_lane(m)));
      });
    } else {
      for_each_point(cloud, [&](std::size_t, const Point3<S>& p) {
        if (!scan.inside(p)) return;
        if (const auto key = voxel_key(p, inverse_leaf_))
          mark(*key);
        else
          ++out.out_of_range;
      });
    }
    out.counts = scan.counts(cloud);
    out.counts.kept -= out.out_of_range;
    return out;
  }

 private:
  struct NoPayload {};
  using Recent = detail::RecentVoxels<NoPayload>;

  Settings settings_;
  S inverse_leaf_;
  VoxelTable bricks_;                // brick key -> index into masks_
  std::vector<detail::Brick> masks_;  // kept across calls, cleared brick by brick
  Recent recent_;
};

}  // namespace feeler
