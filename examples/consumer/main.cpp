// Built against an installed feeler by the install test: includes the umbrella header and runs.
#include <cstdio>

#include <feeler/feeler.hpp>

int main() {
  const feeler::Cloud<double> cloud{{0.001, 0.001, 0.001}, {0.002, 0.002, 0.002}, {0.5, 0.5, 0.5}};
  const auto voxels = feeler::voxel_downsample(cloud, 0.01);
  std::printf("feeler %s: %zu points -> %zu voxels\n", FEELER_VERSION_STRING, cloud.size(), voxels.centroids.size());
  return voxels.centroids.size() == 2 ? 0 : 1;
}
