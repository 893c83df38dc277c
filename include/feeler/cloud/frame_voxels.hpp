// One read of a frame for the two things the agent takes from it (paper II.C and II.G): the voxel
// count of the whole finite frame (the gist) and the voxel centroids of the points inside a region
// (the object within reach). The frame is read once; only the blocks holding object points are read
// again, from cache, for their sums. The results are those of VoxelCounter::count(frame) and
// VoxelGrid::downsample(frame, region), bit for bit.
#pragma once

#include <bit>
#include <concepts>
#include <cstddef>
#include <vector>

#include "feeler/cloud/detail/centroid_sums.hpp"
#include "feeler/cloud/detail/voxel_bits.hpp"
#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/point_block.hpp"
#include "feeler/cloud/voxel_count.hpp"
#include "feeler/cloud/voxel_grid.hpp"
#include "feeler/cloud/voxel_key.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

template <class S>
struct FrameVoxelsResult {
  VoxelCount frame;       ///< every finite point's voxels: VoxelCounter::count(frame)
  VoxelResult<S> object;  ///< the region's centroids: VoxelGrid::downsample(frame, region)
};

/// Both passes in one. Keep one per pipeline so its buffers are reused frame to frame.
template <std::floating_point S = float>
class FrameVoxels {
 public:
  struct Settings {
    S leaf_size_m = S(0.01);  ///< paper II.C: 1 cm, for the gist and the object alike
  };

  FrameVoxels() : FrameVoxels(Settings{}) {}
  explicit FrameVoxels(const Settings& settings) : settings_(settings) {
    FEELER_CHECK(std::isfinite(settings.leaf_size_m) && settings.leaf_size_m > 0, "FrameVoxels::Settings",
                 "leaf_size_m must be finite and > 0");
    inverse_leaf_ = S(1) / settings.leaf_size_m;
  }

  const Settings& settings() const { return settings_; }

  template <PointCloud C, class R>
  requires std::same_as<scalar_t<C>, S> && Region<R, S> FrameVoxelsResult<S> measure(const C& frame, const R& region) {
    FrameVoxelsResult<S> out;
    measure_into(frame, region, out);
    return out;
  }

  /// As measure, writing into `out` so its buffers are reused too.
  template <PointCloud C, class R>
  requires std::same_as<scalar_t<C>, S> && Region<R, S>
  void measure_into(const C& frame, const R& region, FrameVoxelsResult<S>& out) {
    bits_.clear();
    sums_.clear();
    std::size_t voxels = 0, frame_out_of_range = 0, object_out_of_range = 0;
    detail::RegionScan<Everywhere, S> finite(Everywhere{});
    detail::RegionScan<R, S> inside(region);
    if constexpr (BlockCloud<C>) {
      // The gist's loop marks every block and only notes the blocks with object lanes; the object's
      // sums follow over those (a few percent of the frame, still in cache). Adding them in the same
      // loop measured slower than the two passes apart: its state no longer fit the registers.
      object_blocks_.clear();
      const float inverse_leaf = inverse_leaf_;
      auto mark = [&](std::size_t i0, const PointBlock& b, unsigned lanes) FEELER_ALWAYS_INLINE {
        const unsigned in = inside.inside(b, lanes);  // before the early return: it counts every block
        const unsigned m = finite.inside(b, lanes);
        if (!m) return;
        const detail::BlockKeys keys(b, inverse_leaf);
        if (m & ~keys.valid) [[unlikely]]  // rare, and popcount is a library call on baseline x86-64
          frame_out_of_range += static_cast<std::size_t>(std::popcount(m & ~keys.valid));
        if (in) object_blocks_.push_back({i0, in});
        voxels += bits_.mark_block(keys, m & keys.valid);
      };
      for_each_block(frame, mark);
      auto* const recent = sums_.entries();
      const auto* const base = reinterpret_cast<const unsigned char*>(cloud_traits_t<C>::data(frame));
      const std::size_t stride = cloud_traits_t<C>::stride_bytes(frame);
      for (const ObjectBlock& o : object_blocks_) {
        const detail::BlockKeys keys(load_block(frame, o.start), inverse_leaf);
        if (o.lanes & ~keys.valid) [[unlikely]]
          object_out_of_range += static_cast<std::size_t>(std::popcount(o.lanes & ~keys.valid));
        if (const unsigned kept = o.lanes & keys.valid)
          sums_.add_block(recent, base + o.start * stride, stride, keys, kept);
      }
    } else {
      const std::size_t n = feeler::size(frame);
      for (std::size_t i = 0; i < n; ++i) {
        const Point3<S>& p = feeler::point(frame, i);
        const bool in = inside.inside(p);
        if (!finite.inside(p)) continue;
        const auto key = voxel_key(p, inverse_leaf_);
        if (!key) {
          ++frame_out_of_range, object_out_of_range += in;
          continue;
        }
        if (in) sums_.add(p, *key);
        voxels += bits_.mark(*key);
      }
    }
    out.frame.voxels = voxels;
    out.frame.counts = finite.counts(frame);
    out.frame.counts.kept -= frame_out_of_range;
    out.frame.out_of_range = frame_out_of_range;
    sums_.finish(out.object.centroids, out.object.points_per_voxel);
    out.object.counts = inside.counts(frame);
    out.object.counts.kept -= object_out_of_range;
    out.object.out_of_range = object_out_of_range;
  }

 private:
  struct ObjectBlock {
    std::size_t start;  ///< the block's first point
    unsigned lanes;     ///< its lanes inside the region
  };

  Settings settings_;
  S inverse_leaf_;
  detail::VoxelBits bits_;
  detail::CentroidSums<S> sums_;
  std::vector<ObjectBlock> object_blocks_;  // the blocks with object lanes, reused frame to frame
};

}  // namespace feeler
