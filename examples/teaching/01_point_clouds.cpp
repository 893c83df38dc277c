// Lesson 01: what feeler calls a point cloud, and the front end every frame goes through.
// Look at: the same algorithm accepting three storage layouts without a copy, and the
// FilterCounts report that says where every input point went.
#include <array>
#include <cstdio>
#include <limits>
#include <vector>

#include <feeler/cloud.hpp>

#include "lesson.hpp"

// A sensor driver's own point struct: xyz plus fields feeler never reads.
struct SensorPoint {
  float x, y, z;
  float intensity;
  unsigned ring;
};

int main() {
  std::printf("Lesson 01: point clouds\n\n");

  // 1. The built-in models. Algorithms only see the PointCloud concept (CloudTraits gives size and
  //    point(i)), so a vector of Eigen points and a vector of arrays are both clouds.
  feeler::Cloud<float> eigen_cloud = {{0.0f, 0.0f, 1.0f}, {0.1f, 0.0f, 1.0f}, {5.0f, 0.0f, 1.0f}};
  std::vector<std::array<float, 3>> array_cloud = {{0.0f, 0.0f, 1.0f}, {0.1f, 0.0f, 1.0f}, {5.0f, 0.0f, 1.0f}};
  static_assert(feeler::PointCloud<decltype(eigen_cloud)> && feeler::PointCloud<decltype(array_cloud)>);
  static_assert(feeler::PointCloud<std::vector<float>> == false);  // no x, y, z: rejected at compile time
  const feeler::Box<float> near{.min = {-1.0f, -1.0f, 0.0f}, .max = {1.0f, 1.0f, 2.0f}};
  std::printf("Cloud<float>: %zu of %zu points in the box; vector<array<float,3>>: %zu of %zu\n",
              feeler::crop(eigen_cloud, near).counts.kept, feeler::size(eigen_cloud),
              feeler::crop(array_cloud, near).counts.kept, feeler::size(array_cloud));

  // 2. An interleaved buffer: a StridedView reads xyz in place, whatever else each point carries.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<SensorPoint> raw;
  for (int i = 0; i < 400; ++i) {  // a 20 x 20 patch, 1 m ahead, 0.5 cm apart
    raw.push_back({0.005f * float(i % 20), 0.005f * float(i / 20), 1.0f, 0.5f, 0u});
  }
  raw.push_back({nan, nan, nan, 0.0f, 0u});     // an invalid pixel, as depth sensors report them
  raw.push_back({3.0f, 0.0f, 4.0f, 0.0f, 0u});  // far away: out of the antenna's reach
  const auto view = feeler::StridedView<float>(&raw[0].x, raw.size(), sizeof(SensorPoint));
  std::printf("StridedView over %zu SensorPoints, stride %zu bytes (no copy)\n\n", view.size(), view.stride_bytes());

  // 3. The front end. Every filter reports input = kept + non_finite + outside, so a frame that
  //    lost its object can be told apart from a frame that was never seen (all NaN).
  const auto finite = feeler::finite(view);
  std::printf("finite:      input %zu  kept %zu  non_finite %zu  outside %zu\n", finite.counts.input,
              finite.counts.kept, finite.counts.non_finite, finite.counts.outside);
  const feeler::Sphere<float> reach{.center = {0.0f, 0.0f, 0.0f}, .radius_m = 1.5f};
  const auto cropped = feeler::crop(view, reach);
  std::printf("crop (1.5 m): input %zu  kept %zu  non_finite %zu  outside %zu\n", cropped.counts.input,
              cropped.counts.kept, cropped.counts.non_finite, cropped.counts.outside);

  // 4. The 1 cm voxel grid (paper II.C): 400 points 0.5 cm apart collapse to about a quarter, one
  //    centroid per voxel; the crop is fused into the same pass.
  feeler::VoxelGrid<float> grid({.leaf_size_m = 0.01f});
  const auto voxels = grid.downsample(view, reach);
  std::printf("voxel 1 cm:  %zu points -> %zu centroids (first: %.4f %.4f %.4f, from %u points)\n", voxels.counts.kept,
              voxels.centroids.size(), voxels.centroids[0].x(), voxels.centroids[0].y(), voxels.centroids[0].z(),
              voxels.points_per_voxel[0]);

  lesson::expect(finite.counts.kept == 401 && finite.counts.non_finite == 1, "finite keeps all but the NaN");
  lesson::expect(cropped.counts.kept == 400 && cropped.counts.outside == 1, "crop cuts the far point");
  lesson::expect(voxels.centroids.size() == 100, "a 10 cm x 10 cm patch fills 10 x 10 voxels");
  std::printf("\nWhat to look at: the counts always add up to the input; nothing is dropped silently.\n");
  std::printf("lesson 01 done\n");
}
