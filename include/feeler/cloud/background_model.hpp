// Background voxel model and foreground extraction for the calibration (paper II.B, thesis 4.3:
// the role PCL's octree change detector plays): points in voxels the background lacks. It lives in
// cloud/ because it is built from the cloud's own block scans, which stay private to this folder.
#pragma once

#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "feeler/cloud/detail/recent_voxels.hpp"
#include "feeler/cloud/detail/voxel_bricks.hpp"
#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/for_each_point.hpp"
#include "feeler/cloud/point_block.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/cloud/voxel_key.hpp"
#include "feeler/cloud/voxel_table.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

/// Where every input point of a foreground extraction went. input == non_finite + beyond_depth +
/// out_of_range + background + border + sparse + kept.
struct ForegroundCounts {
  std::size_t input = 0;
  std::size_t non_finite = 0;    ///< NaN or Inf (invalid pixels)
  std::size_t beyond_depth = 0;  ///< z <= 0 or z > max_depth_m: the paper's depth filter (0 without a limit)
  std::size_t out_of_range = 0;  ///< voxel index overflows 32 bits
  std::size_t background = 0;    ///< in a voxel the background holds
  std::size_t border = 0;        ///< in a voxel touching a background voxel (reject_border_voxels)
  std::size_t sparse = 0;        ///< in a new voxel with fewer than min_points_per_voxel points
  std::size_t kept = 0;          ///< foreground
};

template <class S>
struct Foreground {
  Cloud<S> points;                     ///< foreground points, in input order
  std::vector<std::uint32_t> indices;  ///< parallel to points: each one's index in the input cloud (its pixel)
  std::size_t voxels = 0;              ///< foreground voxels kept
  std::size_t voxels_cut = 0;          ///< new voxels rejected as border or sparse
  ForegroundCounts counts;
};

/// What learning the background used.
struct BackgroundCounts {
  std::size_t input = 0;
  std::size_t used = 0;    ///< finite, within the depth limit, voxel in range
  std::size_t voxels = 0;  ///< background voxels after this frame (union of all learned frames)
};

/// Occupancy of the scene without the antenna, in voxels of leaf_size_m, after the depth filter.
/// Learning and extraction are one pass each over the points, with buffers reused across frames
/// (no per-point allocation). Not thread-safe: foreground() uses member scratch buffers.
///
/// Storage: one bit per voxel in 8 x 8 x 8 bricks (detail/voxel_bricks.hpp), the bricks found
/// through the voxel table.
template <std::floating_point S = float>
class BackgroundModel {
 public:
  struct Settings {
    /// Change-detection resolution. Not in the paper (it uses an octree of unstated resolution);
    /// 1 cm, the paper's voxel size elsewhere (II.C), keeps a 2 cm tip several voxels wide.
    S leaf_size_m = S(0.01);
    /// The paper's depth filter d (Algorithm 1): points with z beyond it are dropped from the
    /// background and from every new frame. Paper: "the maximum estimated range from the robot's
    /// arm in the sensor frame"; 1.5 m (1 m antenna plus mounting offset) is not in the paper.
    /// nullopt: no depth filter at all, every finite point takes part (any sign of z), as in PCL's
    /// change detector.
    std::optional<S> max_depth_m = S(1.5);
    /// The paper's "second procedure to reduce false positives": a new voxel is foreground only
    /// with at least this many points; lone flying pixels and speckle stay out. Not in the paper.
    std::uint32_t min_points_per_voxel = 3;
    /// Also treat the 26 neighbours of every background voxel as background. Depth noise moves
    /// points of a surface lying near a voxel face into the next voxel; without this those show
    /// up as foreground. Costs: a tip closer than one voxel to a background surface loses those
    /// voxels, fine for calibration poses in free space. Checked only for new voxels, so it adds
    /// nothing per point. Not in the paper.
    bool reject_border_voxels = true;
  };

  BackgroundModel() : BackgroundModel(Settings{}) {}
  explicit BackgroundModel(const Settings& s) : s_(s) {
    const char* where = "BackgroundModel::Settings";
    FEELER_CHECK(std::isfinite(s.leaf_size_m) && s.leaf_size_m > 0, where, "leaf_size_m must be finite and > 0");
    FEELER_CHECK(!s.max_depth_m || (std::isfinite(*s.max_depth_m) && *s.max_depth_m > 0), where,
                 "max_depth_m must be finite and > 0 (nullopt: no depth limit)");
    FEELER_CHECK(s.min_points_per_voxel >= 1 && s.min_points_per_voxel <= max_min_points, where,
                 "min_points_per_voxel must be in [1, 252]");
    inverse_leaf_ = S(1) / s.leaf_size_m;
  }

  const Settings& settings() const { return s_; }
  std::size_t voxels() const { return voxels_; }
  bool empty() const { return voxels_ == 0; }

  /// Forgets the background.
  void clear() {
    recent_bricks_.reset();
    frame_bricks_.reset();
    bricks_.clear();
    masks_.clear();
    voxels_ = 0;
  }

  /// Whether the background holds voxel `key`.
  bool contains(const VoxelKey& key) const {
    const std::uint32_t b = bricks_.find(brick_of(key));
    return b != VoxelTable::npos && masks_[b].test(bit_of(key));
  }

  /// Replaces the background with the occupancy of `cloud`.
  template <PointCloud C>
  requires std::same_as<scalar_t<C>, S> BackgroundCounts learn(const C& cloud) {
    clear();
    return add(cloud);
  }

  /// Adds the occupancy of `cloud` to the background (a union over frames covers pixels that
  /// flicker between frames).
  template <PointCloud C>
  requires std::same_as<scalar_t<C>, S> BackgroundCounts add(const C& cloud) {
    recent_bricks_.reset();
    frame_bricks_.reset();  // masks_ may move, and cached "no brick here" answers go stale
    std::size_t out_of_range = 0;
    auto mark = [&](std::uint32_t slot, const VoxelKey& brick, unsigned bit) FEELER_ALWAYS_INLINE {
      auto& e = recent_bricks_.at(slot);
      if (!(e.key == brick)) [[unlikely]] {
        const auto [index, inserted] = bricks_.insert(brick);
        if (inserted) masks_.push_back({});
        e = {brick, index, {}};
      }
      voxels_ += masks_[e.index].set(bit);
    };
    detail::RegionScan<DepthLimit, S> scan(depth_limit());
    for_each_voxel(cloud, scan, out_of_range,
                   [&](std::uint32_t slot, const VoxelKey& brick, unsigned bit, std::size_t, const VoxelKey&)
                       FEELER_ALWAYS_INLINE { mark(slot, brick, bit); });
    return {.input = feeler::size(cloud), .used = scan.counts(cloud).kept - out_of_range, .voxels = voxels_};
  }

  /// The points of `cloud` in voxels the background lacks.
  template <PointCloud C>
  requires std::same_as<scalar_t<C>, S> Foreground<S> foreground(const C& cloud) {
    Foreground<S> out;
    foreground_into(cloud, out);
    return out;
  }

  /// As foreground(), writing into `out` so its buffer is reused too.
  template <PointCloud C>
  requires std::same_as<scalar_t<C>, S>
  void foreground_into(const C& cloud, Foreground<S>& out) {
    constexpr std::uint32_t npos = VoxelTable::npos;
    FEELER_CHECK(feeler::size(cloud) <= UINT32_MAX, "BackgroundModel::foreground", "more than 2^32-1 points");
    out.points.clear();
    out.indices.clear();
    out.voxels = out.voxels_cut = 0;
    ForegroundCounts& counts = out.counts;
    counts = {};
    counts.input = feeler::size(cloud);
    candidates_.clear();
    counters_.clear();
    counter_table_.clear();
    recent_counters_.reset();

    // Pass 1 over the frame: background or not, without a branch (in a noisy frame the two
    // interleave at random); the others are written down with their voxel key.
    if (pending_.size() < feeler::size(cloud)) pending_.resize(feeler::size(cloud));
    Pending* pending = pending_.data();
    std::size_t out_of_range = 0, background = 0, new_voxels = 0;
    auto visit = [&](std::uint32_t slot, const VoxelKey& brick, unsigned bit, std::size_t i, const VoxelKey& key)
                     FEELER_ALWAYS_INLINE {
                       auto& e = frame_bricks_.at(slot);
                       if (!(e.key == brick)) [[unlikely]] {
                         const std::uint32_t b = bricks_.find(brick);
                         e = {brick, b, b == npos ? &no_brick_ : &masks_[b]};
                       }
                       const bool in_background = e.payload->test(bit);
                       background += in_background;
                       *pending = {key, static_cast<std::uint32_t>(i)};
                       pending += !in_background;
                     };
    detail::RegionScan<DepthLimit, S> scan(depth_limit());
    for_each_voxel(cloud, scan, out_of_range, visit);
    const FilterCounts scanned = scan.counts(cloud);
    counts.non_finite = scanned.non_finite;
    counts.beyond_depth = scanned.outside;
    counts.out_of_range = out_of_range;
    counts.background = background;

    // Pass 2 over those: count points per new voxel, saturating at min_points (only "at least"
    // matters). Counters sit in 4 x 4 x 4 blocks of one cache line, found through a cache of
    // recent blocks: a frame's new voxels (noise around surfaces, the tip) come in clusters.
    const auto min_points = static_cast<std::uint8_t>(s_.min_points_per_voxel);
    for (const Pending* q = pending_.data(); q != pending; ++q) {
      const VoxelKey block = counter_block_of(q->key);
      auto& c = recent_counters_.at(Bricks::slot(block));
      if (!(c.key == block)) [[unlikely]] {
        const auto [index, inserted] = counter_table_.insert(block);
        if (inserted) counters_.push_back({});
        c = {block, index, {}};
      }
      const auto counter = static_cast<std::uint8_t>(counter_of(q->key));
      std::uint8_t& n = counters_[c.index].n[counter];
      new_voxels += n == 0;
      n += n < min_points;
      candidates_.push_back({q->point, c.index, counter});
    }

    // Pass 3 over the candidates, in input order: a voxel's noise tests run at its first
    // candidate and are remembered in its counter, then every candidate is kept or cut.
    out.points.reserve(candidates_.size());
    out.indices.reserve(candidates_.size());
    for (const Candidate& c : candidates_) {
      std::uint8_t& n = counters_[c.block].n[c.counter];
      if (n < sparse_cut) {  // not tested yet: a count, not a verdict
        const bool border = n >= min_points && s_.reject_border_voxels &&
                            touches_background(voxel_of(counter_table_.keys()[c.block], c.counter));
        n = n < min_points ? sparse_cut : border ? tested_cut : tested_keep;
        out.voxels += n == tested_keep;
      }
      if (n == tested_keep) {
        out.points.push_back(feeler::point(cloud, c.point));
        out.indices.push_back(c.point);
      } else
        ++(n == tested_cut ? counts.border : counts.sparse);
    }
    out.voxels_cut = new_voxels - out.voxels;
    counts.kept = out.points.size();
  }

 private:
  using Brick = detail::Brick;
  static VoxelKey brick_of(const VoxelKey& k) { return detail::brick_of(k); }
  static unsigned bit_of(const VoxelKey& k) { return detail::bit_of(k); }

  /// A point not in the background, from pass 1.
  struct Pending {
    VoxelKey key;
    std::uint32_t point;
  };
  /// A point in a new voxel: its index in the frame and its voxel's counter.
  struct Candidate {
    std::uint32_t point, block;
    std::uint8_t counter;
  };
  /// Points per voxel of a 4 x 4 x 4 block of new voxels, saturating at min_points_per_voxel;
  /// after pass 2's tests a counter holds one of the verdicts below instead.
  struct CounterBlock {
    std::uint8_t n[64] = {};
  };
  static constexpr std::uint8_t sparse_cut = 253, tested_cut = 254, tested_keep = 255;
  static constexpr std::uint32_t max_min_points = 252;  // counts stay below the verdicts
  static VoxelKey counter_block_of(const VoxelKey& k) { return {k.x >> 2, k.y >> 2, k.z >> 2}; }
  static unsigned counter_of(const VoxelKey& k) {
    return unsigned(k.x & 3) | unsigned(k.y & 3) << 2 | unsigned(k.z & 3) << 4;
  }
  static VoxelKey voxel_of(const VoxelKey& block, unsigned counter) {  // inverse of the two above
    return {static_cast<std::int32_t>(static_cast<std::uint32_t>(block.x) * 4u + (counter & 3)),
            static_cast<std::int32_t>(static_cast<std::uint32_t>(block.y) * 4u + (counter >> 2 & 3)),
            static_cast<std::int32_t>(static_cast<std::uint32_t>(block.z) * 4u + (counter >> 4 & 3))};
  }

  /// The paper's depth filter as a region: 0 < z <= max_depth_m; without a limit, any finite z
  /// (-inf < z <= inf: the same two compares, so the scan does not branch on the setting).
  struct DepthLimit {
    S min_m, max_m;
    bool contains(const Point3<S>& p) const { return p.z() > min_m && p.z() <= max_m; }
    Mask4 contains(const PointBlock& b) const requires std::same_as<S, float> { return b.z > min_m && b.z <= max_m; }
  };
  DepthLimit depth_limit() const {
    constexpr S inf = std::numeric_limits<S>::infinity();
    return s_.max_depth_m ? DepthLimit{S(0), *s_.max_depth_m} : DepthLimit{-inf, inf};
  }

  struct NoPayload {};
  /// Brick key -> index into masks_ (npos: the background has no such brick), for recent bricks:
  /// consecutive pixels and the row above mostly fall in the same few bricks.
  using Bricks = detail::RecentVoxels<NoPayload>;
  /// The same for foreground(): the payload points at the brick (at no_brick_ if absent), so the
  /// background test needs no branch. Reset whenever masks_ changes.
  using FrameBricks = detail::RecentVoxels<const Brick*>;

  /// brick_of, bit_of and the cache slot of each lane's voxel key.
  struct BlockBricks {
    std::int32_t x[4], y[4], z[4];
    std::uint32_t bit[4];
    typename Bricks::BlockSlots slots;
    FEELER_ALWAYS_INLINE explicit BlockBricks(const detail::BlockKeys& k)
        : slots(k.kx >> 3, k.ky >> 3, k.kz >> 3) {  // arithmetic shifts: they floor
      (k.kx >> 3).copy_to(x, simd::stdx::element_aligned);
      (k.ky >> 3).copy_to(y, simd::stdx::element_aligned);
      (k.kz >> 3).copy_to(z, simd::stdx::element_aligned);
      const detail::Int4 b = (k.kx & 7) | (k.ky & 7) << 3 | (k.kz & 7) << 6;
      simd::stdx::static_simd_cast<simd::UInt4>(b).copy_to(bit, simd::stdx::element_aligned);
    }
    VoxelKey key(int j) const { return {x[j], y[j], z[j]}; }
  };

  bool touches_background(const VoxelKey& k) const {
    // The 26 neighbours lie in at most 8 bricks: look each brick up once.
    VoxelKey cached_key{};
    const Brick* cached = nullptr;
    bool have_cached = false;
    for (std::int32_t dx = -1; dx <= 1; ++dx)
      for (std::int32_t dy = -1; dy <= 1; ++dy)
        for (std::int32_t dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          // Unsigned arithmetic: no overflow UB at the 32-bit edge (+-2,147 km at 1 cm).
          const VoxelKey n{static_cast<std::int32_t>(static_cast<std::uint32_t>(k.x) + static_cast<std::uint32_t>(dx)),
                           static_cast<std::int32_t>(static_cast<std::uint32_t>(k.y) + static_cast<std::uint32_t>(dy)),
                           static_cast<std::int32_t>(static_cast<std::uint32_t>(k.z) + static_cast<std::uint32_t>(dz))};
          const VoxelKey bk = brick_of(n);
          if (!have_cached || !(bk == cached_key)) {
            const std::uint32_t b = bricks_.find(bk);
            cached = b == VoxelTable::npos ? nullptr : &masks_[b];
            cached_key = bk;
            have_cached = true;
          }
          if (cached && cached->test(bit_of(n))) return true;
        }
    return false;
  }

  /// Calls f(slot, brick, bit, i, key) for every point i inside the depth filter whose voxel key
  /// exists: its brick, the brick's cache slot and its bit in the brick. Four points at a time
  /// where the cloud allows. Counts what scan cut, and the keys out of range.
  template <PointCloud C, class F>
  FEELER_ALWAYS_INLINE void for_each_voxel(const C& cloud, detail::RegionScan<DepthLimit, S>& scan,
                                           std::size_t& out_of_range, F&& f) const {
    if constexpr (BlockCloud<C>) {
      for_each_block(cloud, [&](std::size_t i0, const PointBlock& b, unsigned lanes) FEELER_ALWAYS_INLINE {
        unsigned m = scan.inside(b, lanes);
        if (!m) return;
        const detail::BlockKeys keys(b, inverse_leaf_);
        if (m & ~keys.valid) out_of_range += static_cast<std::size_t>(std::popcount(m & ~keys.valid));
        const BlockBricks bricks(keys);
        for (m &= keys.valid; m; m &= m - 1) {
          const int j = lowest_lane(m);
          f(bricks.slots.slot[j], bricks.key(j), bricks.bit[j], i0 + static_cast<std::size_t>(j), keys.key(j));
        }
      });
    } else {
      for_each_point(cloud, [&](std::size_t i, const Point3<S>& p) {
        if (!scan.inside(p)) return;
        const auto key = voxel_key(p, inverse_leaf_);
        if (!key) return void(++out_of_range);
        const VoxelKey brick = brick_of(*key);
        f(Bricks::slot(brick), brick, bit_of(*key), i, *key);
      });
    }
  }

  Settings s_;
  S inverse_leaf_;
  VoxelTable bricks_;  // brick key -> index into masks_
  Bricks recent_bricks_;
  FrameBricks frame_bricks_;
  static inline const Brick no_brick_{};
  std::vector<Brick> masks_;
  std::size_t voxels_ = 0;
  // Scratch of foreground(), reused frame to frame.
  VoxelTable counter_table_;  // counter block key -> index into counters_
  std::vector<CounterBlock> counters_;
  Bricks recent_counters_;
  std::vector<Pending> pending_;
  std::vector<Candidate> candidates_;
};

}  // namespace feeler
