// The scene gist of paper II.G: "the ratio of points obtained from a down-sampled version of the
// point cloud over the number of points in the original point cloud", over the whole finite frame.
#pragma once

#include <concepts>
#include <cstddef>

#include "feeler/cloud/voxel_count.hpp"

namespace feeler {

struct Gist {
  double value = 0;             ///< voxel_count / point_count; 0 for a frame with no finite point
  std::size_t voxel_count = 0;  ///< occupied voxels
  std::size_t point_count = 0;  ///< finite points that reached a voxel
  FilterCounts points;          ///< the frame: kept, non_finite, and voxel indices out of range
};

/// The gist of a voxel count over a whole frame. A frame with no finite point (a blinded sensor) has gist 0,
/// so against any real reference it reads as a change: the robot should look again.
inline Gist gist_of(const VoxelCount& c) {
  Gist g;
  g.points = c.counts;
  g.point_count = c.counts.kept;
  g.voxel_count = c.voxels;
  g.value = g.point_count ? double(g.voxel_count) / double(g.point_count) : 0.0;
  return g;
}

/// Measures the gist of successive frames, reusing one voxel counter's memory. (The agent reads the gist
/// and the object in one pass instead: cloud/frame_voxels.hpp.) The voxels are VoxelGrid's
/// (the same keys), counted without their centroids: the gist needs only how many there are.
template <std::floating_point S = float>
class GistMeter {
 public:
  struct Settings {
    /// The paper does not give the gist's leaf; 1 cm is its voxel size elsewhere (II.C).
    S leaf_size_m = S(0.01);
  };

  GistMeter() : GistMeter(Settings{}) {}
  explicit GistMeter(const Settings& settings) : settings_(settings), counter_({.leaf_size_m = settings.leaf_size_m}) {}

  const Settings& settings() const { return settings_; }

  /// The gist of a whole frame (gist_of its voxel count).
  template <PointCloud C>
  requires std::same_as<scalar_t<C>, S> Gist measure(const C& frame) { return gist_of(counter_.count(frame)); }

 private:
  Settings settings_;
  VoxelCounter<S> counter_;
};

}  // namespace feeler
