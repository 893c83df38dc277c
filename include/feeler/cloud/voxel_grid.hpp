// Voxel-grid downsampling, one centroid per occupied voxel (paper II.C: the 1 cm voxelisation;
// paper II.G: the gist's voxel count). One pass, optional crop fused in, no per-point allocation.
#pragma once

#include <cstdint>
#include <vector>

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
    // Neighbouring pixels of a depth image mostly share a voxel: remembering the last voxel
    // skips the hash probe for most points of an organised frame.
    VoxelKey last_key{};
    std::uint32_t last = detail::VoxelTable::npos;
    detail::RegionScan<R, S> scan(region);
    const S inverse_leaf = inverse_leaf_;
    const std::size_t n = feeler::size(cloud);
    for (std::size_t i = 0; i < n; ++i) {  // a plain loop: state in locals, not in captures
      const Point3<S>& p = feeler::point(cloud, i);
      if (!scan.inside(p)) continue;
      const auto key = voxel_key(p, inverse_leaf);
      if (!key) {
        ++out_of_range;
        continue;
      }
      if (last == detail::VoxelTable::npos || !(*key == last_key)) {
        const auto [index, inserted] = table_.insert(*key);
        if (inserted) sums_.push_back({});
        last = index;
        last_key = *key;
      }
      Sum& sum = sums_[last];
      sum.x += p.x();
      sum.y += p.y();
      sum.z += p.z();
      ++sum.n;
    }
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
  struct Sum {
    double x = 0, y = 0, z = 0;  // double: exact enough for any point count and coordinate
    std::uint32_t n = 0;
  };

  Settings settings_;
  S inverse_leaf_;
  detail::VoxelTable table_;
  std::vector<Sum> sums_;
};

/// One-shot voxel downsampling of the finite points of `cloud`.
template <PointCloud C>
VoxelResult<scalar_t<C>> voxel_downsample(const C& cloud, scalar_t<C> leaf_size_m) {
  return VoxelGrid<scalar_t<C>>({.leaf_size_m = leaf_size_m}).downsample(cloud);
}

}  // namespace feeler
