// The running sums behind VoxelGrid's centroids: a recent-voxel cache of partial sums in front of
// the voxel table, flushed into one sum per voxel. VoxelGrid and FrameVoxels add through it, so both
// sum each voxel's points in the same order and give the same centroids bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "feeler/cloud/detail/recent_voxels.hpp"
#include "feeler/cloud/point_block.hpp"
#include "feeler/cloud/voxel_key.hpp"
#include "feeler/cloud/voxel_table.hpp"

namespace feeler::detail {

template <class S>
class CentroidSums {
 public:
  struct alignas(16) Sum {
    // double: exact enough for any coordinate; the count too, as the pair (z, n) adds at once.
    double x = 0, y = 0, z = 0, n = 0;
    Sum& operator+=(const Sum& o) {
      x += o.x, y += o.y, z += o.z, n += o.n;
      return *this;
    }
    void add(const Point3<S>& p) { add(p.data()); }
    FEELER_ALWAYS_INLINE void add(const S* p) {
      if constexpr (std::same_as<S, float>) {  // (x, y) and (z, 1) as two pairs of doubles
        using simd::Double2, simd::Float2;
        // Copies, not dereferences: a strided cloud's points may sit at any byte offset.
        float xy[2], pz;
        std::memcpy(xy, p, sizeof xy);
        std::memcpy(&pz, p + 2, sizeof pz);
        const Double2 sum_xy = Double2(&x, simd::stdx::vector_aligned) +
                               simd::stdx::static_simd_cast<Double2>(Float2(xy, simd::stdx::element_aligned));
        const Double2 sum_zn =
            Double2(&z, simd::stdx::vector_aligned) + Double2([&](auto j) { return j == 0 ? double{pz} : 1.0; });
        sum_xy.copy_to(&x, simd::stdx::vector_aligned);
        sum_zn.copy_to(&z, simd::stdx::vector_aligned);
      } else {
        x += p[0], y += p[1], z += p[2], n += 1;
      }
    }
  };
  using Recent = RecentVoxels<Sum>;

  /// Also empties the recent-voxel cache if a pass filled it and never finished: finish() empties it, but a pass
  /// that stopped on an exception leaves partial sums there whose indices belong to the table cleared here.
  void clear() {
    table_.clear();
    sums_.clear();
    if (filled_) recent_.reset(), filled_ = false;
  }

  /// Adds p to voxel `key`. Each point adds into its voxel's entry in the recent-voxel cache (L1); a
  /// miss moves the evicted entry's sum into sums_ and finds the new key in the table. No branch on
  /// "same voxel as the last point": with about one change per four pixels it mispredicts too often.
  FEELER_ALWAYS_INLINE void add(const Point3<S>& p, const VoxelKey& key) {
    typename Recent::Entry& e = recent_.at(Recent::slot(key));
    if (!(e.key == key)) [[unlikely]]
      replace(e, key);
    e.payload.add(p);
  }

  /// Adds the lanes `m` (valid keys only) of the block of points at `p` (`stride` bytes apart),
  /// whose keys are `keys`. `recent` is entries(), hoisted by the caller's loop.
  FEELER_ALWAYS_INLINE void add_block(typename Recent::Entry* recent, const unsigned char* p, std::size_t stride,
                                      const BlockKeys& keys, unsigned m) {
    const typename Recent::BlockLookup lookup(recent, keys);
    unsigned hits = lookup.hits_of(keys);
    auto keep = [&](int j) FEELER_ALWAYS_INLINE {
      typename Recent::Entry* const e = lookup.entry[j];
      if (!((hits >> j) & 1)) [[unlikely]] {
        replace(*e, keys.key(j));
        hits = lookup.hits_of(keys);  // a later lane may share the entry: it holds key j now
      }
      e->payload.add(reinterpret_cast<const float*>(p + static_cast<std::size_t>(j) * stride));
    };
    if (m == 0xF) {  // the common case, unrolled: a loop over the bits mispredicts its exit
      keep(0), keep(1), keep(2), keep(3);
      return;
    }
    for (; m; m &= m - 1) keep(lowest_lane(m));
  }

  typename Recent::Entry* entries() { return recent_.entries(); }

  /// Flushes the cache and writes one centroid and count per voxel, in order of first occupancy.
  void finish(Cloud<S>& centroids, std::vector<std::uint32_t>& points_per_voxel) {
    recent_.drain([&](const typename Recent::Entry& e) { sums_[e.index] += e.payload; });
    filled_ = false;
    centroids.resize(sums_.size());
    points_per_voxel.resize(sums_.size());
    for (std::size_t v = 0; v < sums_.size(); ++v) {
      const Sum& s = sums_[v];
      const double inv = 1.0 / s.n;
      centroids[v] = Point3<S>(static_cast<S>(s.x * inv), static_cast<S>(s.y * inv), static_cast<S>(s.z * inv));
      points_per_voxel[v] = static_cast<std::uint32_t>(s.n);
    }
  }

  /// Occupied voxel keys, in order of first occupancy.
  const std::vector<VoxelKey>& keys() const { return table_.keys(); }

 private:
  /// A cache miss: the entry's sum moves to its voxel, and the entry takes `key` (found in or
  /// added to the table). Out of line, so the hot loop keeps its registers.
  [[gnu::noinline]] void replace(typename Recent::Entry& e, VoxelKey key) {
    filled_ = true;  // every entry is filled here first: the hot path needs no flag
    if (e.index != Recent::npos) sums_[e.index] += e.payload;
    const auto [index, inserted] = table_.insert(key);
    if (inserted) sums_.push_back({});
    Recent::assign(e, key, index);
  }

  VoxelTable table_;
  Recent recent_;
  std::vector<Sum> sums_;
  bool filled_ = false;  // recent_ may hold entries that finish() has not drained
};

}  // namespace feeler::detail
