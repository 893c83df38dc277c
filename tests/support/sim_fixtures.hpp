// Test support for the tests that drive the simulator: the small camera most of them render with.
#pragma once

#include <numbers>

#include <Eigen/Geometry>

#include "feeler/sim/depth_camera.hpp"

namespace feeler::test {

inline constexpr double kDeg = std::numbers::pi / 180;
inline const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();  ///< a camera or antenna at the world origin

/// Quarter resolution, the default camera's field of view: four times fewer rays keep the tests fast under
/// sanitizers, and 1 cm voxels at < 1.5 m stay well covered.
inline sim::DepthCamera small_camera() {
  return sim::DepthCamera(
      {.width_px = 320, .height_px = 240, .fx_px = 262.5, .fy_px = 262.5, .cx_px = 159.5, .cy_px = 119.5});
}

}  // namespace feeler::test
