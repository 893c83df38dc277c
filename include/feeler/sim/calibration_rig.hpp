// A simulated robot standing still for the babbling calibration (paper II.B, thesis Algorithm 1): one
// object that is both the antenna (feeler::AntennaDriver) and the depth camera (feeler::DepthSource), so
// every frame shows the tip sphere and the rod where the last move really left them.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Geometry>

#include "feeler/antenna/driver.hpp"
#include "feeler/antenna/kinematics.hpp"
#include "feeler/calibration/depth_source.hpp"
#include "feeler/core/check.hpp"
#include "feeler/sim/antenna.hpp"
#include "feeler/sim/depth_camera.hpp"
#include "feeler/sim/world.hpp"

namespace feeler::sim {

class CalibrationRig {
 public:
  struct Settings {
    SimAntenna::Settings antenna = {};  ///< the true mount: what the calibration should recover
    /// The rod is drawn as a rigid cylinder this thick, so the tip fit must ignore it as on the real
    /// antenna; 0 draws the tip alone. Not in the paper.
    double rod_radius_m = 0.005;
    std::uint64_t frame_seed = 1;  ///< frame i's sensor noise uses frame_seed + i
  };

  /// `world` and `camera` must outlive the rig; the camera stays at `T_world_camera` (the robot stands still).
  CalibrationRig(const World& world, const DepthCamera& camera, const Eigen::Isometry3d& T_world_camera)
      : CalibrationRig(world, camera, T_world_camera, Settings{}) {}
  CalibrationRig(const World& world, const DepthCamera& camera, const Eigen::Isometry3d& T_world_camera,
                 const Settings& s)
      : world_(&world),
        camera_(&camera),
        T_world_camera_(T_world_camera),
        s_(s),
        antenna_(world, T_world_camera, s.antenna) {
    FEELER_CHECK(std::isfinite(s.rod_radius_m) && s.rod_radius_m >= 0 && s.rod_radius_m < s.antenna.tip_radius_m,
                 "sim::CalibrationRig::Settings", "rod_radius_m must lie in [0, tip_radius_m)");
  }

  /// The AntennaDriver call: SimAntenna's (contact along the sweep with the world's rigid bodies).
  MoveResult move_to(const JointTarget& target) { return antenna_.move_to(target); }

  /// The DepthSource call: the world, the tip and the rod where the joints are now.
  Cloud<float> capture() {
    const JointTarget& j = antenna_.joints();
    std::array<Body, 2> parts{antenna_.tip_body(j), rod_body(j)};
    const std::size_t n = s_.rod_radius_m > 0 && j.extension_m > 1e-3 ? 2 : 1;  // no rod to draw when retracted
    return camera_->render(*world_, T_world_camera_, s_.frame_seed + frames_++, std::span(parts.data(), n));
  }

  const SimAntenna& antenna() const { return antenna_; }
  const AntennaKinematics& kinematics() const { return antenna_.kinematics(); }
  /// The truth in the calibration's convention: p_A = T_antenna_camera * p_C.
  Eigen::Isometry3d T_antenna_camera() const { return antenna_.T_camera_antenna().inverse(); }
  std::uint64_t frames() const { return frames_; }

 private:
  Body rod_body(const JointTarget& j) const {
    const Eigen::Isometry3d T_world_antenna = T_world_camera_ * antenna_.T_camera_antenna();
    const Eigen::Vector3d joint = T_world_antenna.translation();
    const Eigen::Vector3d tip = T_world_antenna * AntennaKinematics::forward(j);
    const double length = std::max((tip - joint).norm(), 1e-6);
    return {Cylinder{(joint + tip) / 2, (tip - joint) / length, s_.rod_radius_m, length / 2}, Material::Rigid};
  }

  const World* world_;
  const DepthCamera* camera_;
  Eigen::Isometry3d T_world_camera_;
  Settings s_;
  SimAntenna antenna_;
  std::uint64_t frames_ = 0;
};

static_assert(AntennaDriver<CalibrationRig>);
static_assert(DepthSource<CalibrationRig>);

}  // namespace feeler::sim
