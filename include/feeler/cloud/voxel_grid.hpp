// Voxel-grid downsampling, one centroid per occupied voxel (paper II.C: the 1 cm voxelisation;
// paper II.G: the gist's voxel count). One pass, optional crop fused in, no per-point allocation.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include "feeler/cloud/detail/recent_voxels.hpp"
#include "feeler/cloud/detail/voxel_table.hpp"
#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/voxel_key.hpp"

namespace feeler {

template <class S>
struct VoxelResult {
  Cloud<S> centroids;                         ///< one per voxel, in order of first occupancy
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
    requires std::same_as<scalar_t<C>, S> && Region<R, S>
  VoxelResult<S> downsample(const C& cloud, const R& region = {}) {
    VoxelResult<S> out;
    downsample_into(cloud, region, out);
    return out;
  }

  /// As downsample, writing into `out` so its buffers are reused too.
  template <PointCloud C, class R = Everywhere>
    requires std::same_as<scalar_t<C>, S> && Region<R, S>
  void downsample_into(const C& cloud, const R& region, VoxelResult<S>& out) {
    table_.clear();
    sums_.clear();
    std::size_t out_of_range = 0;
    // Each point adds into its voxel's entry in the recent-voxel cache (L1); a miss moves the
    // evicted entry's sum into sums_ and finds the new key in the table. No branch on "same
    // voxel as the last point": with about one change per four pixels it mispredicts too often.
    auto sum_of = [&](std::uint32_t slot, const VoxelKey& key) FEELER_ALWAYS_INLINE -> Sum& {
      typename Recent::Entry& e = recent_.at(slot);
      if (!(e.key == key)) [[unlikely]] {
        if (e.index != Recent::npos) sums_[e.index] += e.payload;
        const auto [index, inserted] = table_.insert(key);
        if (inserted) sums_.push_back({});
        e = {key, index, {}};
      }
      return e.payload;
    };
    detail::RegionScan<R, S> scan(region);
    if constexpr (detail::BlockCloud<C>) {
#if FEELER_POINT_BLOCKS
      // Inside a sphere well within the key range every key exists: skip the per-block check.
      bool bounded = false;
      if constexpr (std::same_as<R, Sphere<S>>) {
        bounded = (region.center.cwiseAbs().maxCoeff() + region.radius_m) * inverse_leaf_ < S(1 << 30);
      }
      detail::for_each_block(cloud, [&](std::size_t i0, const detail::PointBlock& b, unsigned lanes) FEELER_ALWAYS_INLINE {
        unsigned m = scan.inside(b, lanes);
        if (!m) return;
        const detail::BlockKeys keys(b, inverse_leaf_, bounded);
        if (m & ~keys.valid) out_of_range += static_cast<std::size_t>(std::popcount(m & ~keys.valid));
        m &= keys.valid;
        const typename Recent::BlockSlots slots(keys);
        if (m == 0xF) {  // the common case, unrolled: a loop over the bits mispredicts its exit
          for (int j = 0; j < 4; ++j) sum_of(slots.slot[j], keys.key(j)).add(feeler::point(cloud, i0 + static_cast<std::size_t>(j)));
          return;
        }
        for (; m; m &= m - 1) {
          const int j = detail::lowest_lane(m);
          sum_of(slots.slot[j], keys.key(j)).add(feeler::point(cloud, i0 + static_cast<std::size_t>(j)));
        }
      });
#endif
    } else {
      const S inverse_leaf = inverse_leaf_;
      const std::size_t n = feeler::size(cloud);
      for (std::size_t i = 0; i < n; ++i) {  // a plain loop: state in locals, not in captures
        const Point3<S>& p = feeler::point(cloud, i);
        if (!scan.inside(p)) continue;
        const auto key = voxel_key(p, inverse_leaf);
        if (key) sum_of(Recent::slot(*key), *key).add(p);
        else ++out_of_range;
      }
    }
    recent_.drain([&](const typename Recent::Entry& e) { sums_[e.index] += e.payload; });
    out.counts = scan.counts(cloud);
    out.counts.kept -= out_of_range;
    out.out_of_range = out_of_range;
    out.centroids.resize(sums_.size());
    out.points_per_voxel.resize(sums_.size());
    for (std::size_t v = 0; v < sums_.size(); ++v) {
      const Sum& s = sums_[v];
      const double inv = 1.0 / s.n;
      out.centroids[v] = Point3<S>(static_cast<S>(s.x * inv), static_cast<S>(s.y * inv), static_cast<S>(s.z * inv));
      out.points_per_voxel[v] = s.n;
    }
  }

  /// Occupied voxel keys of the last call, parallel to its centroids.
  const std::vector<VoxelKey>& keys() const { return table_.keys(); }

 private:
  struct alignas(16) Sum {
    double x = 0, y = 0, z = 0;  // double: exact enough for any point count and coordinate
    std::uint32_t n = 0;
    Sum& operator+=(const Sum& o) {
      x += o.x, y += o.y, z += o.z, n += o.n;
      return *this;
    }
    void add(const Point3<S>& p) {
#if FEELER_POINT_BLOCKS
      if constexpr (std::same_as<S, float>) {  // x and y as one pair: fewer instructions per point
        double xy;  // the two floats x, y as one 8-byte load
        std::memcpy(&xy, p.data(), sizeof xy);
        _mm_store_pd(&x, _mm_add_pd(_mm_load_pd(&x), _mm_cvtps_pd(_mm_castpd_ps(_mm_set_sd(xy)))));
        z += p.z();
        ++n;
        return;
      }
#endif
      x += p.x(), y += p.y(), z += p.z(), ++n;
    }
  };

  using Recent = detail::RecentVoxels<Sum>;

  Settings settings_;
  S inverse_leaf_;
  detail::VoxelTable table_;
  Recent recent_;
  std::vector<Sum> sums_;
};

/// One-shot voxel downsampling of the finite points of `cloud`.
template <PointCloud C>
VoxelResult<scalar_t<C>> voxel_downsample(const C& cloud, scalar_t<C> leaf_size_m) {
  return VoxelGrid<scalar_t<C>>({.leaf_size_m = leaf_size_m}).downsample(cloud);
}

}  // namespace feeler
