// Simulated ground robot that drives forward and gets stuck (paper II.G, III traversal tests).
// It carries the camera in small steps and stops at a rigid or dense-bendable primitive in its path.
#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "feeler/core/check.hpp"
#include "feeler/sim/world.hpp"

namespace feeler::sim {

/// Robot pose on the ground: camera position (x_m, z_m) in the world, heading yaw_rad about the
/// vertical (0: along +z).
struct RobotPose {
  double x_m = 0;
  double z_m = 0;
  double yaw_rad = 0;
};

struct StepResult {
  double advanced_m = 0;               ///< how far the robot moved this step
  bool stuck = false;                  ///< something in the footprint stopped it
  std::optional<std::size_t> blocker;  ///< index into World::bodies of what stopped it
};

class SimRobot {
 public:
  struct Settings {
    /// Not in the paper, which gives no height; the thesis (ch. 4) puts the sensor "around the bumper level".
    double camera_height_m = 0.3;
    double width_m = 0.35;  ///< paper II: 45 cm x 35 cm x 65 cm robot
    double body_height_m = 0.65;
    double ground_clearance_m = 0.03;  ///< not in the paper
    double step_m = 0.05;              ///< one progression step; not in the paper
    double probe_spacing_m = 0.01;     ///< spacing of the contact rays across the front face
  };

  /// `world` must outlive the robot. The camera sits at the centre of the robot's front face.
  explicit SimRobot(const World& world) : SimRobot(world, RobotPose{}, Settings{}) {}
  SimRobot(const World& world, const RobotPose& start, const Settings& s) : world_(&world), s_(s), pose_(start) {
    const char* where = "sim::SimRobot::Settings";
    FEELER_CHECK(s.camera_height_m > 0 && s.width_m > 0 && s.body_height_m > 0, where,
                 "camera_height_m, width_m and body_height_m must be positive");
    FEELER_CHECK(s.ground_clearance_m >= 0 && s.ground_clearance_m < s.body_height_m, where,
                 "need 0 <= ground_clearance_m < body_height_m");
    FEELER_CHECK(s.step_m > 0 && s.probe_spacing_m > 0, where, "step_m and probe_spacing_m must be positive");
  }

  const RobotPose& pose() const { return pose_; }
  const Settings& settings() const { return s_; }
  bool stuck() const { return stuck_; }
  double travelled_m() const { return travelled_m_; }

  /// The camera pose (level, at camera_height_m) for DepthCamera::render and SimAntenna.
  Eigen::Isometry3d T_world_camera() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(Eigen::Vector3d(pose_.x_m, -s_.camera_height_m, pose_.z_m))
        .rotate(Eigen::AngleAxisd(pose_.yaw_rad, Eigen::Vector3d::UnitY()));
    return T;
  }

  /// Drives forward by step_m (or `distance_m`), stopping at the first blocking contact.
  StepResult step() { return step(s_.step_m); }
  StepResult step(double distance_m) {
    FEELER_CHECK(distance_m >= 0 && std::isfinite(distance_m), "sim::SimRobot::step", "distance_m must be >= 0");
    const Eigen::Vector3d fwd(std::sin(pose_.yaw_rad), 0, std::cos(pose_.yaw_rad));
    const Eigen::Vector3d right(std::cos(pose_.yaw_rad), 0, -std::sin(pose_.yaw_rad));
    const Eigen::Vector3d base(pose_.x_m, 0, pose_.z_m);
    const double half_w = 0.5 * s_.width_m;

    // Bodies that can stop the robot and overlap the swept volume of the front face.
    const Eigen::Vector3d ends[4] = {base - half_w * right, base + half_w * right,
                                     base - half_w * right + distance_m * fwd,
                                     base + half_w * right + distance_m * fwd};
    Aabb swept{ends[0], ends[0], true};
    for (const auto& e : ends) swept.extend({e, e, true});
    swept.min.y() = -s_.body_height_m;
    swept.max.y() = -s_.ground_clearance_m;
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < world_->bodies.size(); ++i) {
      const Body& b = world_->bodies[i];
      if (!b.ground && blocks_robot(b.material) && bounds(b.shape).overlaps(swept)) candidates.push_back(i);
    }

    StepResult r{distance_m, false, std::nullopt};
    const int nu = static_cast<int>(std::ceil(s_.width_m / s_.probe_spacing_m));
    const int nv = static_cast<int>(std::ceil((s_.body_height_m - s_.ground_clearance_m) / s_.probe_spacing_m));
    for (std::size_t i : candidates) {
      for (int a = 0; a <= nu; ++a) {
        for (int c = 0; c <= nv; ++c) {
          const double lateral = -half_w + s_.width_m * a / nu;
          const double h = s_.ground_clearance_m + (s_.body_height_m - s_.ground_clearance_m) * c / nv;
          const Ray ray{base + lateral * right + Eigen::Vector3d(0, -h, 0), fwd};
          const auto t = intersect(ray, world_->bodies[i].shape, 0.0);
          if (t && *t <= r.advanced_m) r = {*t, true, i};
        }
      }
    }
    pose_.x_m += r.advanced_m * fwd.x();
    pose_.z_m += r.advanced_m * fwd.z();
    travelled_m_ += r.advanced_m;
    stuck_ = r.stuck;
    return r;
  }

 private:
  const World* world_;
  Settings s_;
  RobotPose pose_;
  bool stuck_ = false;
  double travelled_m_ = 0;
};

}  // namespace feeler::sim
