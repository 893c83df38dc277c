// How many voxels a cloud occupies, without their centroids (paper II.G: the gist is a voxel count over a
// point count). The same partition as VoxelGrid (voxel_key, the same leaf), kept as one bit per voxel in
// 8 x 8 x 8 bricks: no sums to add, and a frame's voxels fit in cache. Buffers are reused across frames.
#pragma once

#include <bit>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "feeler/cloud/detail/voxel_bits.hpp"
#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/for_each_point.hpp"
#include "feeler/cloud/point_block.hpp"
#include "feeler/cloud/voxel_key.hpp"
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
    bits_.clear();
    VoxelCount out;
    auto mark = [&](const VoxelKey& key) FEELER_ALWAYS_INLINE { out.voxels += bits_.mark(key); };
    detail::RegionScan<R, S> scan(region);
    if constexpr (BlockCloud<C>) {
      const float inverse_leaf = inverse_leaf_;
      for_each_block(cloud, [&](std::size_t, const PointBlock& b, unsigned lanes) FEELER_ALWAYS_INLINE {
        unsigned m = scan.inside(b, lanes);
        if (!m) return;
        const detail::BlockKeys keys(b, inverse_leaf);
        if (m & ~keys.valid) [[unlikely]]  // rare, and popcount is a library call on baseline x86-64
          out.out_of_range += static_cast<std::size_t>(std::popcount(m & ~keys.valid));
        out.voxels += bits_.mark_block(keys, m & keys.valid);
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
  Settings settings_;
  S inverse_leaf_;
  detail::VoxelBits bits_;  // kept across calls
};

}  // namespace feeler
