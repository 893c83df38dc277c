// Voxel-grid downsampling, one centroid per occupied voxel (paper II.C: the 1 cm voxelisation;
// paper II.G: the gist's voxel count). One pass, optional crop fused in, no per-point allocation.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include "feeler/cloud/detail/centroid_sums.hpp"
#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/voxel_key.hpp"
#include "feeler/cloud/voxel_table.hpp"

namespace feeler {

template <class S>
struct VoxelResult {
  Cloud<S> centroids;                           ///< one per voxel, in order of first occupancy
  std::vector<std::uint32_t> points_per_voxel;  ///< parallel to centroids
  FilterCounts counts;  ///< kept = points that reached a voxel; input = kept + non_finite + outside + out_of_range
  std::size_t out_of_range = 0;  ///< finite points whose voxel index overflows 32 bits (dropped)
};

/// Reusable voxel grid: keep one per pipeline so its table's memory is reused frame to frame.
/// Output order is the order in which voxels are first hit in input order: deterministic.
template <std::floating_point S = float>
class VoxelGrid {
 public:
  struct Settings {
    S leaf_size_m = S(0.01);  ///< paper II.C: 1 cm
  };

  VoxelGrid() : VoxelGrid(Settings{}) {}
  explicit VoxelGrid(const Settings& settings) : settings_(settings) {
    FEELER_CHECK(std::isfinite(settings.leaf_size_m) && settings.leaf_size_m > 0, "VoxelGrid::Settings",
                 "leaf_size_m must be finite and > 0");
    inverse_leaf_ = S(1) / settings.leaf_size_m;
  }

  const Settings& settings() const { return settings_; }

  /// Centroids of the voxels holding finite points inside `region`.
  template <PointCloud C, class R = Everywhere>
  requires std::same_as<scalar_t<C>, S> && Region<R, S> VoxelResult<S> downsample(const C& cloud,
                                                                                  const R& region = {}) {
    VoxelResult<S> out;
    downsample_into(cloud, region, out);
    return out;
  }

  /// As downsample, writing into `out` so its buffers are reused too.
  template <PointCloud C, class R = Everywhere>
  requires std::same_as<scalar_t<C>, S> && Region<R, S>
  void downsample_into(const C& cloud, const R& region, VoxelResult<S>& out) {
    sums_.clear();
    std::size_t out_of_range = 0;
    detail::RegionScan<R, S> scan(region);
    if constexpr (BlockCloud<C>) {
      // Two loops, each with the registers to itself: a lean scan up to a block with points
      // inside, then (out of line) the voxel work up to a block without; a frame crosses the
      // reach a few times per row. As one loop, the out-of-reach blocks measured 10% slower.
      // Each run of the lean loop counts into a fresh local scan, merged at the hand-over, and the
      // voxel loop into one of its own: with one scan for both, GCC kept two of the lean loop's
      // counters in memory (a store and a reload per block, 3% more instructions per frame).
      const detail::RegionScan<R, S> fresh(region);
      detail::RegionScan<R, S> voxel_scan(region);
      const std::size_t n = feeler::size(cloud);
      for (std::size_t i = 0; i < n;) {
        unsigned m = 0;
        std::size_t at = 0;
        detail::RegionScan<R, S> lean = fresh;
        i = for_each_block_from(cloud, i,
                                [&](std::size_t i0, const PointBlock& b, unsigned lanes) FEELER_ALWAYS_INLINE {
                                  m = lean.inside(b, lanes), at = i0;
                                  return m == 0;
                                });
        scan.merge(lean);
        if (m) i = add_inside(cloud, region, at, m, voxel_scan, out_of_range);
      }
      scan.merge(voxel_scan);
    } else {
      const S inverse_leaf = inverse_leaf_;
      const std::size_t n = feeler::size(cloud);
      for (std::size_t i = 0; i < n; ++i) {  // a plain loop: state in locals, not in captures
        const Point3<S>& p = feeler::point(cloud, i);
        if (!scan.inside(p)) continue;
        const auto key = voxel_key(p, inverse_leaf);
        if (key)
          sums_.add(p, *key);
        else
          ++out_of_range;
      }
    }
    sums_.finish(out.centroids, out.points_per_voxel);
    out.counts = scan.counts(cloud);
    out.counts.kept -= out_of_range;
    out.out_of_range = out_of_range;
  }

  /// Occupied voxel keys of the last call, parallel to its centroids.
  const std::vector<VoxelKey>& keys() const { return sums_.keys(); }

 private:
  /// Adds the points of the block at `at` (its inside lanes: m, counted by the caller) and of
  /// the blocks after it while they have points inside (counted into scan); returns where the
  /// next block starts.
  template <class C, class R>
  [[gnu::noinline]] std::size_t add_inside(const C& cloud, const R& region, std::size_t at, unsigned m,
                                           detail::RegionScan<R, S>& scan, std::size_t& out_of_range) {
    // Locals, not members or the caller's: they stay in registers across the rare miss call.
    // Its own scan too, merged into the caller's at the end.
    detail::RegionScan<R, S> local(region);
    std::size_t local_out_of_range = 0;
    auto* const recent = sums_.entries();
    const auto* const base = reinterpret_cast<const unsigned char*>(cloud_traits_t<C>::data(cloud));
    const std::size_t stride = cloud_traits_t<C>::stride_bytes(cloud);
    const float inverse_leaf = inverse_leaf_;
    auto add_block = [&](std::size_t i0, const PointBlock& b, unsigned m) FEELER_ALWAYS_INLINE {
      const detail::BlockKeys keys(b, inverse_leaf);
      if (m & ~keys.valid) local_out_of_range += static_cast<std::size_t>(std::popcount(m & ~keys.valid));
      sums_.add_block(recent, base + i0 * stride, stride, keys, m & keys.valid);
    };
    add_block(at, load_block(cloud, at), m);
    const std::size_t next = for_each_block_from(
        cloud, at + 4, [&](std::size_t i0, const PointBlock& b, unsigned lanes) FEELER_ALWAYS_INLINE {
          const unsigned inside = local.inside(b, lanes);
          if (inside) add_block(i0, b, inside);
          return inside != 0;
        });
    scan.merge(local);
    out_of_range += local_out_of_range;
    return next;
  }

  Settings settings_;
  S inverse_leaf_;
  detail::CentroidSums<S> sums_;
};

/// One-shot voxel downsampling of the finite points of `cloud`.
template <PointCloud C>
VoxelResult<scalar_t<C>> voxel_downsample(const C& cloud, scalar_t<C> leaf_size_m) {
  return VoxelGrid<scalar_t<C>>({.leaf_size_m = leaf_size_m}).downsample(cloud);
}

}  // namespace feeler
