// A deterministic 640x480 Kinect-like frame for benchmarks: a level camera about 0.3 m above a
// ground plane, a wall 3 m ahead and a box-shaped object 0.78 m ahead, ray-cast, with axial noise
// sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 and about 15% invalid pixels (NaN) in blobs.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <feeler/cloud/traits.hpp>
#include <feeler/core/random.hpp>

namespace feeler::bench {

struct FrameSpec {
  int width = 640, height = 480;
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
  // Off the 1 cm voxel boundaries on purpose: a noisy plane lying exactly on one is a worst case
  // (points flip between two voxels) that real frames never hit.
  double camera_height_m = 0.305;  ///< ground plane at y = +camera_height_m (y points down)
  double wall_distance_m = 3.004;
  double object_distance_m = 0.783;  ///< front face of a 0.2 m x 0.2 m box standing on the ground
  double object_size_m = 0.2;
  double invalid_share = 0.15;  ///< target share of NaN pixels, placed in round blobs
};

/// Row-major organised frame (index = row * width + col) in the camera frame, NaN = invalid.
inline Cloud<float> kinect_frame(std::uint64_t seed = 1, const FrameSpec& spec = {}) {
  SplitMix64 rng(seed);
  const int w = spec.width, h = spec.height;
  std::vector<unsigned char> invalid(static_cast<std::size_t>(w) * h, 0);
  std::size_t n_invalid = 0;
  while (n_invalid < spec.invalid_share * w * h) {
    const int bx = static_cast<int>(rng.uniform() * w), by = static_cast<int>(rng.uniform() * h);
    const int r = 2 + static_cast<int>(rng.uniform() * 14);
    for (int y = std::max(0, by - r); y < std::min(h, by + r + 1); ++y)
      for (int x = std::max(0, bx - r); x < std::min(w, bx + r + 1); ++x)
        if ((x - bx) * (x - bx) + (y - by) * (y - by) <= r * r) {
          unsigned char& cell = invalid[static_cast<std::size_t>(y) * w + x];
          n_invalid += !cell;
          cell = 1;
        }
  }
  const double half = spec.object_size_m / 2, oz0 = spec.object_distance_m;
  const double ox0 = -half, ox1 = half, oy0 = spec.camera_height_m - spec.object_size_m, oy1 = spec.camera_height_m;
  Cloud<float> frame(static_cast<std::size_t>(w) * h);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const double dx = (u - spec.cx) / spec.fx, dy = (v - spec.cy) / spec.fy;  // ray (dx, dy, 1)
      double z = spec.wall_distance_m;
      if (dy > 0) z = std::min(z, spec.camera_height_m / dy);  // ground
      const double xo = dx * oz0, yo = dy * oz0;
      if (xo >= ox0 && xo <= ox1 && yo >= oy0 && yo <= oy1) z = std::min(z, oz0);  // object front face
      if (invalid[i]) {
        frame[i] = {nan, nan, nan};
        continue;
      }
      const double sigma = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
      z += sigma * rng.normal();
      frame[i] = {static_cast<float>(dx * z), static_cast<float>(dy * z), static_cast<float>(z)};
    }
  return frame;
}

}  // namespace feeler::bench
