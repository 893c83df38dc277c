// Simulated telescopic antenna modelling feeler::AntennaDriver (paper II.B, II.F).
// The tip extends along the straight line from the joint to the target and is Blocked by the first
// rigid primitive on that line, never by bendable ones.
//
// Frames: the joint pose in the camera frame is T_camera_antenna (p_C = T_camera_antenna * p_A),
// the camera pose in the world is T_world_camera (from the robot or the scene).
#pragma once

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "feeler/antenna/driver.hpp"
#include "feeler/antenna/kinematics.hpp"
#include "feeler/core/check.hpp"
#include "feeler/sim/world.hpp"

namespace feeler::sim {

class SimAntenna {
 public:
  struct Settings {
    AntennaKinematics::Settings kinematics = {};  ///< the paper's joint and reach limits
    /// Joint 5 cm right of and 10 cm below the camera, axes parallel to C; not in the paper
    /// (Fig. 2 shows the antenna on the body under the Kinect).
    Eigen::Vector3d joint_in_camera_m = Eigen::Vector3d(0.05, 0.10, 0.0);
    double tip_radius_m = 0.02;  ///< the spheroid end effector the camera tracks; not in the paper
  };

  /// `world` must outlive the antenna; the camera pose follows the robot via set_camera_pose.
  SimAntenna(const World& world, const Eigen::Isometry3d& T_world_camera)
      : SimAntenna(world, T_world_camera, Settings{}) {}
  SimAntenna(const World& world, const Eigen::Isometry3d& T_world_camera, const Settings& s)
      : world_(&world), kinematics_(s.kinematics), s_(s), T_world_camera_(T_world_camera) {
    FEELER_CHECK(s.joint_in_camera_m.allFinite(), "sim::SimAntenna::Settings", "joint_in_camera_m must be finite");
    FEELER_CHECK(s.tip_radius_m > 0, "sim::SimAntenna::Settings", "tip_radius_m must be positive");
  }

  void set_camera_pose(const Eigen::Isometry3d& T_world_camera) { T_world_camera_ = T_world_camera; }
  const Eigen::Isometry3d& camera_pose() const { return T_world_camera_; }
  const AntennaKinematics& kinematics() const { return kinematics_; }
  const Settings& settings() const { return s_; }

  /// The true mount: what calibration (paper II.B) should recover as the inverse of T_antenna_camera.
  Eigen::Isometry3d T_camera_antenna() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = s_.joint_in_camera_m;
    return T;
  }

  /// Tip centre in C for a joint target (forward kinematics, no limit check).
  Eigen::Vector3d tip_in_camera(const JointTarget& t) const {
    return T_camera_antenna() * AntennaKinematics::forward(t);
  }

  /// The tip as a rigid sphere in the world frame, to pass as `extra` to DepthCamera::render.
  Body tip_body(const JointTarget& t) const {
    return {Ellipsoid{T_world_camera_ * tip_in_camera(t), Eigen::Matrix3d::Identity(),
                      Eigen::Vector3d::Constant(s_.tip_radius_m)},
            Material::Rigid};
  }

  /// The AntennaDriver call. Fault: target outside the joint or reach limits (or not finite).
  MoveResult move_to(const JointTarget& target) {
    ++moves_;
    if (!kinematics_.within_limits(target)) {
      return {MoveStatus::Fault, 0, "target outside the antenna's joint or reach limits"};
    }
    const Eigen::Isometry3d T_world_antenna = T_world_camera_ * T_camera_antenna();
    const Eigen::Vector3d dir =
        T_world_antenna.linear() * AntennaKinematics::forward({target.pan_rad, target.tilt_rad, 1.0});
    const Ray ray{T_world_antenna.translation(), dir};
    const auto hit = world_->first_hit(ray, 0.0, target.extension_m,
                                       [](const Body& b) { return !b.ground && blocks_antenna(b.material); });
    if (hit) return {MoveStatus::Blocked, hit->t, {}};
    return {MoveStatus::Reached, 0, {}};
  }

  int moves() const { return moves_; }  ///< move_to calls so far (haptic interactions)

 private:
  const World* world_;
  AntennaKinematics kinematics_;
  Settings s_;
  Eigen::Isometry3d T_world_camera_;
  int moves_ = 0;
};

static_assert(AntennaDriver<SimAntenna>);

}  // namespace feeler::sim
