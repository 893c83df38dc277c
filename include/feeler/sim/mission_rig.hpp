// A simulated robot for agent/mission.hpp: the base (feeler::RobotBase), the camera
// (feeler::FrameSource) and the antenna (feeler::AntennaDriver), moving together through one world.
// The base's measured progress is the true advance plus noise, as a visual odometry or a localiser
// would give it; its wheel odometry counts the commanded distance even while the wheels slip.
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "feeler/agent/robot_base.hpp"
#include "feeler/core/check.hpp"
#include "feeler/core/random.hpp"
#include "feeler/sim/antenna.hpp"
#include "feeler/sim/depth_camera.hpp"
#include "feeler/sim/robot.hpp"
#include "feeler/sim/world.hpp"

namespace feeler::sim {

class MissionRig {
 public:
  struct Settings {
    SimRobot::Settings robot = {};
    SimAntenna::Settings antenna = {};
    /// Sigma of a step's measured progress; not in the paper (which gives no odometry): 1 cm per 5 cm step
    /// is a poor visual odometry on vegetation.
    double progress_noise_m = 0.01;
  };

  class Base {
   public:
    explicit Base(MissionRig& rig) : rig_(&rig) {}
    BaseMotion drive(double distance_m) {
      const StepResult r = rig_->robot_.step(distance_m);
      rig_->antenna_.set_camera_pose(rig_->robot_.T_world_camera());
      wheel_odometry_m_ += distance_m;
      return {distance_m, r.advanced_m + rig_->s_.progress_noise_m * rig_->noise_.normal()};
    }
    void stop() { ++stops_; }
    double wheel_odometry_m() const { return wheel_odometry_m_; }  ///< what the wheels counted: useless when stuck
    int stops() const { return stops_; }

   private:
    MissionRig* rig_;
    double wheel_odometry_m_ = 0;
    int stops_ = 0;
  };

  class Camera {
   public:
    explicit Camera(MissionRig& rig) : rig_(&rig) {}
    Cloud<float> capture() {
      return rig_->camera_->render(*rig_->world_, rig_->robot_.T_world_camera(), rig_->frame_seed_ + frames_++);
    }
    std::uint64_t frames() const { return frames_; }

   private:
    MissionRig* rig_;
    std::uint64_t frames_ = 0;
  };

  /// `world` and `camera` must outlive the rig; `seed` drives the frames' noise and the odometry's.
  MissionRig(const World& world, const DepthCamera& camera, const RobotPose& start, std::uint64_t seed)
      : MissionRig(world, camera, start, seed, Settings{}) {}
  MissionRig(const World& world, const DepthCamera& camera, const RobotPose& start, std::uint64_t seed,
             const Settings& s)
      : world_(&world),
        camera_(&camera),
        s_(checked(s)),
        robot_(world, start, s.robot),
        antenna_(world, robot_.T_world_camera(), s.antenna),
        noise_(SplitMix64::derived(seed, 1)),
        frame_seed_(SplitMix64::derived(seed, 2).next()) {}
  MissionRig(const MissionRig&) = delete;  // the base and the camera point into it
  MissionRig& operator=(const MissionRig&) = delete;

  Base& base() { return base_; }
  Camera& camera() { return camera_view_; }
  SimAntenna& antenna() { return antenna_; }
  const SimRobot& robot() const { return robot_; }

 private:
  static const Settings& checked(const Settings& s) {
    FEELER_CHECK(std::isfinite(s.progress_noise_m) && s.progress_noise_m >= 0, "sim::MissionRig::Settings",
                 "progress_noise_m must be finite and >= 0");
    return s;
  }

  const World* world_;
  const DepthCamera* camera_;
  Settings s_;
  SimRobot robot_;
  SimAntenna antenna_;
  SplitMix64 noise_;
  std::uint64_t frame_seed_;
  Base base_{*this};
  Camera camera_view_{*this};
};

static_assert(RobotBase<MissionRig::Base>);
static_assert(FrameSource<MissionRig::Camera>);

}  // namespace feeler::sim
