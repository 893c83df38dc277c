// Background voxel model and foreground extraction for the calibration (paper II.B, thesis 4.3:
// the role PCL's octree change detector plays): points in voxels the background lacks.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <vector>

#include "feeler/cloud/detail/for_each_point.hpp"
#include "feeler/cloud/detail/voxel_table.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/cloud/voxel_key.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

/// Where every input point of a foreground extraction went. input == non_finite + beyond_depth +
/// out_of_range + background + border + sparse + kept.
struct ForegroundCounts {
  std::size_t input = 0;
  std::size_t non_finite = 0;    ///< NaN or Inf (invalid pixels)
  std::size_t beyond_depth = 0;  ///< z <= 0 or z > max_depth_m: the paper's depth filter
  std::size_t out_of_range = 0;  ///< voxel index overflows 32 bits
  std::size_t background = 0;    ///< in a voxel the background holds
  std::size_t border = 0;        ///< in a voxel touching a background voxel (reject_border_voxels)
  std::size_t sparse = 0;        ///< in a new voxel with fewer than min_points_per_voxel points
  std::size_t kept = 0;          ///< foreground
};

template <class S>
struct Foreground {
  Cloud<S> points;             ///< foreground points, in input order
  std::size_t voxels = 0;      ///< foreground voxels kept
  std::size_t voxels_cut = 0;  ///< new voxels rejected as border or sparse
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
/// Storage: one bit per voxel in 8 x 8 x 8 bricks (64 bytes, one cache line), the bricks found
/// through the voxel table. Neighbouring pixels mostly fall in the same brick, so a full frame's
/// 150,000 background voxels cost ~20,000 cache lines instead of a table far larger than cache.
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
    S max_depth_m = S(1.5);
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
    FEELER_CHECK(std::isfinite(s.max_depth_m) && s.max_depth_m > 0, where, "max_depth_m must be finite and > 0");
    FEELER_CHECK(s.min_points_per_voxel >= 1, where, "min_points_per_voxel must be >= 1");
    inverse_leaf_ = S(1) / s.leaf_size_m;
  }

  const Settings& settings() const { return s_; }
  std::size_t voxels() const { return voxels_; }
  bool empty() const { return voxels_ == 0; }

  /// Forgets the background.
  void clear() {
    bricks_.clear();
    masks_.clear();
    voxels_ = 0;
  }

  /// Whether the background holds voxel `key`.
  bool contains(const VoxelKey& key) const {
    const std::uint32_t b = bricks_.find(brick_of(key));
    return b != detail::VoxelTable::npos && masks_[b].test(bit_of(key));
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
    BackgroundCounts counts;
    counts.input = feeler::size(cloud);
    VoxelKey last{};
    bool have_last = false;
    Brick* brick = nullptr;
    VoxelKey brick_key{};
    detail::for_each_point(cloud, [&](std::size_t, const Point3<S>& p) {
      if (!(p.z() > 0 && p.z() <= s_.max_depth_m) || !std::isfinite(p.x()) || !std::isfinite(p.y())) return;
      const auto key = voxel_key(p, inverse_leaf_);
      if (!key) return;
      ++counts.used;
      // Neighbouring pixels mostly share a voxel, and more often a brick: skip the probes.
      if (have_last && *key == last) return;
      last = *key;
      const VoxelKey bk = brick_of(*key);
      if (!have_last || !(bk == brick_key)) {
        const auto [index, inserted] = bricks_.insert(bk);
        if (inserted) masks_.push_back({});
        brick = &masks_[index];
        brick_key = bk;
      }
      have_last = true;
      voxels_ += brick->set(bit_of(*key));
    });
    counts.voxels = voxels_;
    return counts;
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
    constexpr std::uint32_t npos = detail::VoxelTable::npos;
    out.points.clear();
    out.voxels = out.voxels_cut = 0;
    ForegroundCounts& counts = out.counts;
    counts = {};
    counts.input = feeler::size(cloud);
    candidates_.clear();
    table_.clear();
    per_voxel_.clear();

    // Pass 1 over the frame: classify each point; keep the new-voxel ones as candidates.
    VoxelKey last{};
    std::uint32_t last_index = npos;  // candidate voxel of `last`, or npos when `last` is background
    bool have_last = false;
    const Brick* brick = nullptr;  // brick of `last`, nullptr when the background has none
    VoxelKey brick_key{};
    detail::for_each_point(cloud, [&](std::size_t, const Point3<S>& p) {
      if (!p.allFinite()) {
        ++counts.non_finite;
        return;
      }
      if (!(p.z() > 0 && p.z() <= s_.max_depth_m)) {
        ++counts.beyond_depth;
        return;
      }
      const auto key = voxel_key(p, inverse_leaf_);
      if (!key) {
        ++counts.out_of_range;
        return;
      }
      if (!have_last || !(*key == last)) {
        last = *key;
        const VoxelKey bk = brick_of(*key);
        if (!have_last || !(bk == brick_key)) {
          const std::uint32_t b = bricks_.find(bk);
          brick = b == npos ? nullptr : &masks_[b];
          brick_key = bk;
        }
        have_last = true;
        if (brick && brick->test(bit_of(*key))) {
          last_index = npos;
        } else {
          const auto [index, inserted] = table_.insert(*key);
          if (inserted) per_voxel_.push_back(0);
          last_index = index;
        }
      }
      if (last_index == npos) {
        ++counts.background;
        return;
      }
      ++per_voxel_[last_index];
      candidates_.push_back({p, last_index});
    });

    // Pass 2 over the new voxels only: the noise tests. per_voxel_ becomes 1 = keep, 0 = cut.
    const auto& keys = table_.keys();
    for (std::uint32_t v = 0; v < per_voxel_.size(); ++v) {
      const bool dense = per_voxel_[v] >= s_.min_points_per_voxel;
      const bool border = dense && s_.reject_border_voxels && touches_background(keys[v]);
      if (!dense) counts.sparse += per_voxel_[v];
      if (border) counts.border += per_voxel_[v];
      per_voxel_[v] = dense && !border;
      ++(per_voxel_[v] ? out.voxels : out.voxels_cut);
    }

    // Pass 3 over the candidates: emit the kept ones, still in input order.
    out.points.reserve(candidates_.size());
    for (const Candidate& c : candidates_)
      if (per_voxel_[c.voxel]) out.points.push_back(c.point);
    counts.kept = out.points.size();
  }

 private:
  /// 8 x 8 x 8 occupancy bits.
  struct Brick {
    std::uint64_t words[8] = {};
    bool test(unsigned bit) const { return (words[bit >> 6] >> (bit & 63)) & 1u; }
    bool set(unsigned bit) {  // true if newly set
      const std::uint64_t m = std::uint64_t{1} << (bit & 63);
      const bool fresh = !(words[bit >> 6] & m);
      words[bit >> 6] |= m;
      return fresh;
    }
  };
  // Arithmetic shift (C++20) floors negative indices too.
  static VoxelKey brick_of(const VoxelKey& k) { return {k.x >> 3, k.y >> 3, k.z >> 3}; }
  static unsigned bit_of(const VoxelKey& k) {
    return unsigned(k.x & 7) | unsigned(k.y & 7) << 3 | unsigned(k.z & 7) << 6;
  }

  struct Candidate {
    Point3<S> point;
    std::uint32_t voxel;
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
            cached = b == detail::VoxelTable::npos ? nullptr : &masks_[b];
            cached_key = bk;
            have_cached = true;
          }
          if (cached && cached->test(bit_of(n))) return true;
        }
    return false;
  }

  Settings s_;
  S inverse_leaf_;
  detail::VoxelTable bricks_;  // brick key -> index into masks_
  std::vector<Brick> masks_;
  std::size_t voxels_ = 0;
  detail::VoxelTable table_;  // new voxels of the current frame
  std::vector<std::uint32_t> per_voxel_;
  std::vector<Candidate> candidates_;
};

}  // namespace feeler
