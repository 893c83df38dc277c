// From a PCD file to a traversability decision, with PCL doing only the file I/O: load, crop to
// the antenna's reach above the ground, 1 cm voxels, describe, recall (paper II.C-D).
//   feeler_pcl_decide                                  writes feeler_pcl_demo_frame.pcd, then decides on it
//   feeler_pcl_decide frame.pcd [memory.txt [ground_y_m]]
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <feeler/cloud.hpp>

#include "feeler_pcl.hpp"

namespace {

/// Where the antenna can reach (paper II.C: drop what is out of reach) and what is not ground.
struct ReachAboveGround {
  feeler::Sphere<float> reach{.center = {0, 0, 0}, .radius_m = 1.0f};  ///< joint at the camera, 1 m (paper)
  float ground_y_m = 0.3f;    ///< camera frame y of the ground (y down): the camera height; not in the paper
  float clearance_m = 0.01f;  ///< points closer to the ground are ground; not in the paper
  bool contains(const feeler::Point3<float>& p) const { return reach.contains(p) && p.y() < ground_y_m - clearance_m; }
};

/// A 640x480 organised frame of a 0.2 m box 0.8 m ahead on the ground, a 1.2 m wall at 3 m, the camera
/// 0.3 m above the ground; NaN where a ray hits nothing within 4 m (as a Kinect reports it).
pcl::PointCloud<pcl::PointXYZ> demo_frame() {
  pcl::PointCloud<pcl::PointXYZ> frame(640, 480);
  const float f = 525, cx = 319.5f, cy = 239.5f, ground_y = 0.3f;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const float dx = (static_cast<float>(u) - cx) / f, dy = (static_cast<float>(v) - cy) / f;
      float t = std::numeric_limits<float>::infinity();
      auto hit = [&](float tt, bool inside) {
        if (inside && tt > 0 && tt < t) t = tt;
      };
      hit(0.8f, std::abs(0.8f * dx) <= 0.1f && 0.8f * dy >= ground_y - 0.2f && 0.8f * dy <= ground_y);  // box front
      if (dy > 0) {
        const float top = (ground_y - 0.2f) / dy;  // box top face
        hit(top, top >= 0.8f && top <= 1.0f && std::abs(top * dx) <= 0.1f);
        hit(ground_y / dy, true);  // ground
      }
      hit(3.0f, 3.0f * dy <= ground_y && 3.0f * dy >= ground_y - 1.2f);  // wall, 1.2 m high
      pcl::PointXYZ& p = frame.at(u, v);
      if (t <= 4.0f) {
        p = {t * dx, t * dy, t};
      } else {
        p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
      }
    }
  }
  frame.is_dense = false;
  return frame;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = argc > 1 ? argv[1] : "feeler_pcl_demo_frame.pcd";
  ReachAboveGround region;
  if (argc > 3) region.ground_y_m = std::stof(argv[3]);
  if (argc == 1) {
    if (pcl::io::savePCDFileBinaryCompressed(path, demo_frame()) != 0) {
      std::printf("cannot write %s\n", path.c_str());
      return 1;
    }
    std::printf("wrote a simulated 640x480 frame to %s\n", path.c_str());
  }

  pcl::PointCloud<pcl::PointXYZ> frame;
  if (pcl::io::loadPCDFile(path, frame) != 0) {
    std::printf("cannot read %s\n", path.c_str());
    return 1;
  }
  std::printf("frame: %u x %u = %zu points from %s\n", frame.width, frame.height, frame.size(), path.c_str());

  // feeler reads the PCL cloud in place (feeler_pcl.hpp): crop and voxelise in one pass.
  feeler::VoxelGrid<float> grid({.leaf_size_m = 0.01f});  // paper II.C: 1 cm
  const feeler::VoxelResult<float> object = grid.downsample(frame, region);
  std::printf("invalid (NaN): %zu, out of reach or ground: %zu, object: %zu points -> %zu voxels of 1 cm\n",
              object.counts.non_finite, object.counts.outside, object.counts.kept, object.centroids.size());
  if (object.centroids.empty()) {
    std::printf("decision: nothing to probe (no object within reach)\n");
    return 0;
  }

  // TODO(adapters): describe (line histogram) and recall against the memory file when
  // include/feeler/descriptor and the memory file format are in place.
  std::printf("decision: unknown (descriptor and recall not wired in this build)\n");
}
