// Simulated telescopic antenna modelling feeler::AntennaDriver (paper II.B, II.F).
// A move interpolates the joints linearly from where the last move left them to the target; the rod
// (the segment from the joint to the tip) is Blocked by the first rigid primitive it meets anywhere
// along that sweep (paper Fig. 5: the scan covers the region between targets), never by bendable ones.
//
// Frames: the joint pose in the camera frame is T_camera_antenna (p_C = T_camera_antenna * p_A),
// the camera pose in the world is T_world_camera (from the robot or the scene).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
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
    /// (which gives no mount; the thesis has arm and sensor "fitted to the robot's body frame").
    Eigen::Vector3d joint_in_camera_m = Eigen::Vector3d(0.05, 0.10, 0.0);
    /// The joint's axes in C (p_C = rotation * p_A + joint): identity, parallel to the camera's. A mount off by
    /// a few degrees is what the babbling calibration (paper II.B) must find.
    Eigen::Matrix3d rotation_in_camera = Eigen::Matrix3d::Identity();
    double tip_radius_m = 0.02;  ///< the spheroid end effector the camera tracks; not in the paper
    /// Contact is checked at poses along the move whose tips lie at most this far apart, so a 2 cm pole
    /// between two targets cannot slip between them; not in the paper.
    double sweep_spacing_m = 0.01;
    /// false: only the target's rod is checked (the model before sweeps; a test fixture for end-pose geometry).
    bool sweep = true;
  };

  /// `world` must outlive the antenna; the camera pose follows the robot via set_camera_pose.
  SimAntenna(const World& world, const Eigen::Isometry3d& T_world_camera)
      : SimAntenna(world, T_world_camera, Settings{}) {}
  SimAntenna(const World& world, const Eigen::Isometry3d& T_world_camera, const Settings& s)
      : world_(&world), kinematics_(s.kinematics), s_(s), T_world_camera_(T_world_camera) {
    FEELER_CHECK(s.joint_in_camera_m.allFinite(), "sim::SimAntenna::Settings", "joint_in_camera_m must be finite");
    FEELER_CHECK(s.rotation_in_camera.allFinite() &&
                     (s.rotation_in_camera.transpose() * s.rotation_in_camera).isIdentity(1e-6) &&
                     s.rotation_in_camera.determinant() > 0,
                 "sim::SimAntenna::Settings", "rotation_in_camera must be a rotation matrix");
    FEELER_CHECK(s.tip_radius_m > 0, "sim::SimAntenna::Settings", "tip_radius_m must be positive");
    // Finer than 0.1 mm only costs time (and would overflow the pose count).
    FEELER_CHECK(std::isfinite(s.sweep_spacing_m) && s.sweep_spacing_m >= 1e-4, "sim::SimAntenna::Settings",
                 "sweep_spacing_m must be finite and >= 1e-4");
    joints_.extension_m = s.kinematics.extension_min_m;
  }

  void set_camera_pose(const Eigen::Isometry3d& T_world_camera) { T_world_camera_ = T_world_camera; }
  const Eigen::Isometry3d& camera_pose() const { return T_world_camera_; }
  const AntennaKinematics& kinematics() const { return kinematics_; }
  const Settings& settings() const { return s_; }

  /// The true mount: what calibration (paper II.B) should recover as the inverse of T_antenna_camera.
  Eigen::Isometry3d T_camera_antenna() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = s_.rotation_in_camera;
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
      return MoveResult::fault("target outside the antenna's joint or reach limits");
    }
    const JointTarget from = s_.sweep ? joints_ : target;
    const int n = s_.sweep ? sweep_steps(from, target) : 1;
    for (int i = 1; i <= n; ++i) {  // the start pose is where the last move left the rod: free
      const double f = double(i) / n;
      const JointTarget at{from.pan_rad + f * (target.pan_rad - from.pan_rad),
                           from.tilt_rad + f * (target.tilt_rad - from.tilt_rad),
                           from.extension_m + f * (target.extension_m - from.extension_m)};
      if (const auto t = rod_contact(at)) {
        // The tip stops against the obstacle, a hair short of it so that the next move starts free.
        joints_ = {at.pan_rad, at.tilt_rad, std::max(*t - kClearance_m, 0.0)};
        return MoveResult::blocked(*t, f, JointTarget{at.pan_rad, at.tilt_rad, *t});
      }
    }
    joints_ = target;
    return MoveResult::reached();
  }

  /// Where the last move left the joints (a retracted rod straight ahead before the first).
  const JointTarget& joints() const { return joints_; }

  int moves() const { return moves_; }  ///< move_to calls so far (haptic interactions)

 private:
  static constexpr double kClearance_m = 1e-6;

  /// Extension at which the rod of pose `j` meets a rigid body (not the ground), if it does.
  std::optional<double> rod_contact(const JointTarget& j) const {
    const Eigen::Isometry3d T_world_antenna = T_world_camera_ * T_camera_antenna();
    const Eigen::Vector3d dir = T_world_antenna.linear() * AntennaKinematics::forward({j.pan_rad, j.tilt_rad, 1.0});
    const Ray ray{T_world_antenna.translation(), dir};
    const auto hit = world_->first_hit(ray, 0.0, j.extension_m,
                                       [](const Body& b) { return !b.ground && blocks_antenna(b.material); });
    if (!hit) return std::nullopt;
    return hit->t;
  }

  /// Poses along a move so that consecutive tips lie within sweep_spacing_m: a tip moves at most
  /// |d extension| + extension x (|d pan| + |d tilt|) between two poses.
  int sweep_steps(const JointTarget& a, const JointTarget& b) const {
    const double reach = std::max(a.extension_m, b.extension_m);
    const double bound = std::abs(b.extension_m - a.extension_m) +
                         reach * (std::abs(b.pan_rad - a.pan_rad) + std::abs(b.tilt_rad - a.tilt_rad));
    return std::max(1, int(std::ceil(bound / s_.sweep_spacing_m)));
  }

  const World* world_;
  AntennaKinematics kinematics_;
  Settings s_;
  Eigen::Isometry3d T_world_camera_;
  JointTarget joints_;  // retracted, straight ahead, until the first move
  int moves_ = 0;
};

static_assert(AntennaDriver<SimAntenna>);

}  // namespace feeler::sim
