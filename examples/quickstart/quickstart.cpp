// Quickstart: a depth frame in, the object points the antenna can reach out, in five calls.
#include <cstdio>
#include <limits>
#include <random>

#include <feeler/feeler.hpp>

int main() {
  // A stand-in for a sensor frame: 20,000 points, some invalid (NaN), in the camera frame.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  feeler::Cloud<float> frame;
  for (int i = 0; i < 20000; ++i) frame.push_back({u(rng), u(rng), 1.5f + u(rng)});
  frame[42].x() = std::numeric_limits<float>::quiet_NaN();

  // Keep what the antenna can reach (1 m around it), then one centroid per 1 cm voxel.
  const feeler::Sphere<float> reach{.center = {0.0f, 0.0f, 0.3f}, .radius_m = 1.0f};
  feeler::VoxelGrid<float> grid({.leaf_size_m = 0.01f});
  const auto voxels = grid.downsample(frame, reach);

  std::printf("frame: %zu points, %zu invalid, %zu out of reach\n", voxels.counts.input,
              voxels.counts.non_finite, voxels.counts.outside);
  std::printf("object: %zu points -> %zu voxel centroids\n", voxels.counts.kept, voxels.centroids.size());
}
