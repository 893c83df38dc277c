// The default babbling pose set (paper II.B: "a babbling behaviour in order to cover its
// configuration space"): a pan x tilt x extension grid inside the joint limits.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "feeler/antenna/kinematics.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

/// The grid. Not in the paper (its pose list is in a lost table): the defaults keep the tip
/// inside a Kinect's 57 x 43 degree view from a joint near the camera and spread it over three
/// depths, so the pairs span a volume (a planar set is refused by RigidFitter).
struct BabblingGrid {
  double pan_half_range_rad = 20 * std::numbers::pi / 180;
  double tilt_half_range_rad = 12 * std::numbers::pi / 180;
  std::size_t pan_steps = 5;
  std::size_t tilt_steps = 3;
  /// Extensions as shares of the kinematics' extension_max_m (clamped to its minimum).
  std::vector<double> extension_shares = {0.55, 0.75, 0.95};
};

/// Grid poses, clamped to the kinematic limits, ordered pan-major in a serpentine (each move
/// short), tilt alternating, extension innermost.
inline std::vector<JointTarget> babbling_poses(const AntennaKinematics& kinematics, const BabblingGrid& grid = {}) {
  const char* where = "BabblingGrid";
  FEELER_CHECK(grid.pan_steps >= 1 && grid.tilt_steps >= 1 && !grid.extension_shares.empty(), where,
               "pan_steps, tilt_steps and extension_shares must not be empty");
  FEELER_CHECK(std::isfinite(grid.pan_half_range_rad) && grid.pan_half_range_rad >= 0 &&
                   std::isfinite(grid.tilt_half_range_rad) && grid.tilt_half_range_rad >= 0,
               where, "half ranges must be finite and >= 0");
  const auto& k = kinematics.settings();
  auto step = [](double half, std::size_t steps, std::size_t i) {
    return steps == 1 ? 0.0 : -half + 2 * half * double(i) / double(steps - 1);
  };
  std::vector<JointTarget> poses;
  for (std::size_t p = 0; p < grid.pan_steps; ++p) {
    for (std::size_t t0 = 0; t0 < grid.tilt_steps; ++t0) {
      const std::size_t t = p % 2 == 0 ? t0 : grid.tilt_steps - 1 - t0;
      for (double share : grid.extension_shares) {
        FEELER_CHECK(std::isfinite(share) && share > 0 && share <= 1, where, "extension_shares must lie in (0, 1]");
        poses.push_back({std::clamp(step(grid.pan_half_range_rad, grid.pan_steps, p), k.pan_min_rad, k.pan_max_rad),
                         std::clamp(step(grid.tilt_half_range_rad, grid.tilt_steps, t), k.tilt_min_rad, k.tilt_max_rad),
                         std::max(share * k.extension_max_m, k.extension_min_m)});
      }
    }
  }
  return poses;
}

}  // namespace feeler
