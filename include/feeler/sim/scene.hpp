// Ready-made encounters for the paper's experiments: one object ahead of the robot (III, Table III).
// The object stands at a typical approach distance, with open space or a wall behind.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "feeler/core/check.hpp"
#include "feeler/sim/detail/generators.hpp"
#include "feeler/sim/detail/rng.hpp"
#include "feeler/sim/objects.hpp"
#include "feeler/sim/world.hpp"

namespace feeler::sim {

enum class Backdrop { Open, Wall };

struct Scene {
  World world;                       ///< ground, the object, and the backdrop wall if any
  SimObject object;                  ///< the object alone (ground truth), bodies in the world frame
  Eigen::Isometry3d T_world_camera;  ///< the robot's starting camera pose (level unless pitched, camera_height_m high)
};

struct SceneSettings {
  /// Not in the paper, which gives no height; the thesis (ch. 4) puts the sensor "around the bumper level".
  double camera_height_m = 0.3;
  /// Distance from the camera to the object's nearest point, drawn per seed in this range: within
  /// the antenna's 1 m reach (paper II), as when the robot stops at a found object. Not in the paper.
  double front_min_m = 0.6;
  double front_max_m = 0.75;
  double lateral_max_m = 0.05;  ///< object offset to either side of the heading
  /// Backdrop::Wall: a rigid wall this far beyond the object's far side (Table III A-2).
  double wall_gap_m = 0.5;
  double wall_width_m = 3.0;
  double wall_height_m = 1.0;
  /// The ground rises ahead at this angle from the point under the camera, the object standing on the slope
  /// (a robot at the foot of a slope); 0: flat, as in the paper. Not in the paper; the ground tests use 5-15 deg.
  double ground_slope_rad = 0;
  /// The camera looks down by this angle (a pitched mount); 0: level, as the paper's Kinect. Not in the paper.
  double camera_pitch_rad = 0;
};

namespace detail {
// head_on: the part of the object straight ahead (bodies within 0.3 m of the heading), not its nearest corner,
// is `front` ahead; a turned wide object then still stands within the antenna's reach.
inline Scene make_scene_at(ObjectKind kind, std::uint64_t seed, Rng& rng, double yaw_rad, bool head_on,
                           Backdrop backdrop, const SceneSettings& s) {
  FEELER_CHECK(s.camera_height_m > 0 && 0 < s.front_min_m && s.front_min_m <= s.front_max_m && s.lateral_max_m >= 0 &&
                   s.wall_gap_m >= 0 && s.wall_width_m > 0 && s.wall_height_m > 0,
               "sim::SceneSettings", "need positive heights and sizes, 0 < front_min_m <= front_max_m");
  FEELER_CHECK(std::abs(s.ground_slope_rad) < 0.5 && std::abs(s.camera_pitch_rad) < 0.5, "sim::SceneSettings",
               "ground_slope_rad and camera_pitch_rad must lie within +-0.5 rad");
  const double front = rng.uniform(s.front_min_m, s.front_max_m);
  const double lateral = rng.uniform(-s.lateral_max_m, s.lateral_max_m);

  // Generate at the origin (turned), then slide it so its nearest point is `front` ahead of the camera.
  const SimObject at_origin = make_object(kind, seed, {0, 0, yaw_rad});
  double near_z = at_origin.bounds().min.z();
  if (head_on) {  // the nearest surface along rays straight ahead, at a few offsets and heights
    double ahead = 1e300;
    Ray ray;
    ray.direction = Eigen::Vector3d::UnitZ();
    for (double x : {-0.2, 0.0, 0.2})
      for (double h : {0.05, 0.15, 0.3, 0.5}) {
        ray.origin = Eigen::Vector3d(x, -h, -100);
        for (const auto& b : at_origin.bodies)
          if (const auto t = intersect(ray, b.shape)) ahead = std::min(ahead, *t - 100);
      }
    if (ahead < 1e300) near_z = ahead;
  }
  const Placement placement{lateral, front - near_z, yaw_rad};
  Scene scene{World{}, make_object(kind, seed, placement), Eigen::Isometry3d::Identity()};
  scene.T_world_camera.translation() = Eigen::Vector3d(0, -s.camera_height_m, 0);
  scene.world.add(make_ground());
  scene.world.add(scene.object.bodies);
  if (backdrop == Backdrop::Wall) {
    const double far_z = scene.object.bounds().max.z() + s.wall_gap_m;
    const Eigen::Vector3d half(0.5 * s.wall_width_m, 0.5 * s.wall_height_m, 0.1);
    scene.world.add(
        {Box{Eigen::Vector3d(0, -half.y(), far_z + half.z()), Eigen::Matrix3d::Identity(), half}, Material::Rigid});
  }
  if (s.ground_slope_rad != 0) {  // about the x axis through the point under the camera: z ahead rises (-y)
    const Eigen::Isometry3d T(Eigen::AngleAxisd(s.ground_slope_rad, Eigen::Vector3d::UnitX()));
    for (Body& b : scene.world.bodies) b.shape = transformed(b.shape, T);
    for (Body& b : scene.object.bodies) b.shape = transformed(b.shape, T);
  }
  if (s.camera_pitch_rad != 0)
    scene.T_world_camera.rotate(Eigen::AngleAxisd(-s.camera_pitch_rad, Eigen::Vector3d::UnitX()));  // z dips (+y)
  return scene;
}
}  // namespace detail

/// The encounter `seed` with an object of `kind`; the same arguments give the same scene. The paper's objects
/// stand with their nearest point at the drawn distance; the larger kinds beyond the paper are met head-on.
inline Scene make_scene(ObjectKind kind, std::uint64_t seed, Backdrop backdrop = Backdrop::Open,
                        const SceneSettings& s = {}) {
  detail::Rng rng = detail::Rng::derived(seed, 1000 + static_cast<std::uint64_t>(kind));
  const bool beyond_paper = static_cast<unsigned>(kind) >= static_cast<unsigned>(ObjectKind::Fence);
  return detail::make_scene_at(kind, seed, rng, 0, beyond_paper, backdrop, s);
}

/// The object instance (kind, seed) met again from another approach: `view` turns it about the vertical
/// (within the kind's yaw jitter) and draws its distance and offset anew. Several views of one instance are
/// the group that grouped leave-one-out leaves out together. The robot meets it head-on: the part straight
/// ahead, not a corner, is at the drawn distance.
inline Scene make_scene_view(ObjectKind kind, std::uint64_t seed, std::uint64_t view,
                             Backdrop backdrop = Backdrop::Open, const SceneSettings& s = {}) {
  detail::Rng rng =
      detail::Rng::derived(seed ^ (view * 0xA24BAED4963EE407ull), 3000 + static_cast<std::uint64_t>(kind));
  const double jitter = detail::yaw_jitter_rad(kind);
  const double yaw = rng.uniform(-jitter, jitter);
  return detail::make_scene_at(kind, seed, rng, yaw, true, backdrop, s);
}

}  // namespace feeler::sim
