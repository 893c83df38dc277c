// A small scripted scene for the calibration tests: a ray-cast depth camera (Kinect-like axial
// noise, invalid pixels) over planes, boxes, balls and rods, plus a fake antenna whose tip ball
// and rod are rendered where the script says the antenna really is.
#pragma once

#include <cmath>
#include <cstdint>
#include <feeler/core/random.hpp>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "feeler/antenna/driver.hpp"
#include "feeler/antenna/kinematics.hpp"
#include "feeler/cloud/traits.hpp"
#include "support/draws.hpp"

namespace feeler::test {

using Rng = feeler::SplitMix64;  // seeded, portable (core/random.hpp)
inline Eigen::Vector3d unit_vector(Rng& rng) { return normal3(rng).normalized(); }

/// Kinect axial noise (Khoshelham and Elberink 2012 style): sigma_z = 0.0012 + 0.0019 (z - 0.4)^2.
inline double kinect_sigma_m(double z_m) { return 0.0012 + 0.0019 * (z_m - 0.4) * (z_m - 0.4); }

struct Plane {  // n . p = d, n unit
  Eigen::Vector3d n;
  double d;
};
struct AaBox {
  Eigen::Vector3d min, max;
};
struct Ball {
  Eigen::Vector3d center;
  double radius;
};
struct Rod {  // open cylinder from a to b
  Eigen::Vector3d a, b;
  double radius;
};

namespace detail {
constexpr double kNoHit = std::numeric_limits<double>::infinity();

inline double hit(const Plane& p, const Eigen::Vector3d& d) {
  const double den = p.n.dot(d);
  if (std::abs(den) < 1e-12) return kNoHit;
  const double t = p.d / den;
  return t > 0 ? t : kNoHit;
}
inline double hit(const AaBox& b, const Eigen::Vector3d& d) {
  double t0 = 0, t1 = kNoHit;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (0 < b.min[k] || 0 > b.max[k]) return kNoHit;
      continue;
    }
    double a = b.min[k] / d[k], c = b.max[k] / d[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  return t0 <= t1 && t0 > 0 ? t0 : kNoHit;
}
inline double hit(const Ball& s, const Eigen::Vector3d& d) {  // d need not be unit
  const double a = d.squaredNorm(), b = -2 * d.dot(s.center), c = s.center.squaredNorm() - s.radius * s.radius;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return kNoHit;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  return t > 0 ? t : kNoHit;
}
inline double hit(const Rod& r, const Eigen::Vector3d& d) {
  const Eigen::Vector3d axis = (r.b - r.a).normalized();
  const double length = (r.b - r.a).norm();
  // Solve |(t d - a) - ((t d - a) . axis) axis|^2 = r^2.
  const Eigen::Vector3d dp = d - d.dot(axis) * axis;
  const Eigen::Vector3d ap = -r.a - (-r.a).dot(axis) * axis;
  const double qa = dp.squaredNorm(), qb = 2 * dp.dot(ap), qc = ap.squaredNorm() - r.radius * r.radius;
  const double disc = qb * qb - 4 * qa * qc;
  if (qa < 1e-15 || disc < 0) return kNoHit;
  for (double t : {(-qb - std::sqrt(disc)) / (2 * qa), (-qb + std::sqrt(disc)) / (2 * qa)}) {
    const double s = (t * d - r.a).dot(axis);
    if (t > 0 && s >= 0 && s <= length) return t;
  }
  return kNoHit;
}
}  // namespace detail

struct Camera {
  int width = 640, height = 480;
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
  double max_range_m = 4.0;     ///< no return beyond (NaN)
  double invalid_share = 0.02;  ///< random invalid pixels (NaN)
};

/// Static primitives in the camera frame.
struct StaticScene {
  std::vector<Plane> planes;
  std::vector<AaBox> boxes;
  std::vector<Ball> balls;
  std::vector<Rod> rods;
};

/// Row-major organised frame of `scene` (index = row * width + col), NaN where invalid.
inline Cloud<float> render(const StaticScene& scene, const Camera& cam, Rng& rng) {
  Cloud<float> out(static_cast<std::size_t>(cam.width) * cam.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);  // z = t
      double t = detail::kNoHit;
      for (const auto& p : scene.planes) t = std::min(t, detail::hit(p, d));
      for (const auto& b : scene.boxes) t = std::min(t, detail::hit(b, d));
      for (const auto& b : scene.balls) t = std::min(t, detail::hit(b, d));
      for (const auto& r : scene.rods) t = std::min(t, detail::hit(r, d));
      Point3<float>& p = out[static_cast<std::size_t>(v) * cam.width + u];
      if (!(t < cam.max_range_m) || rng.uniform() < cam.invalid_share) {
        p = Point3<float>::Constant(nan);
        continue;
      }
      const double z = t + kinect_sigma_m(t) * rng.normal();
      p = (d * z).cast<float>();
    }
  return out;
}

/// What the fake antenna does at a scripted pose.
enum class Script { Normal, Blocked, Fault, Slipped, Passerby };

/// The world: a static scene, and an antenna at T_camera_antenna with a tip ball and a rod.
struct AntennaWorld {
  StaticScene scene;
  Camera camera;
  Eigen::Isometry3d T_camera_antenna = Eigen::Isometry3d::Identity();
  double tip_radius_m = 0.02;
  double rod_radius_m = 0.005;
  JointTarget actual{std::numbers::pi / 2, 0, 0.05};        ///< where the antenna really is
  Eigen::Vector3d slip_offset_m = Eigen::Vector3d::Zero();  ///< tip displacement (in A) when Slipped
  std::optional<AaBox> distractor;                          ///< a passer-by in this frame only

  Cloud<float> render_frame(Rng& rng) const {
    StaticScene s = scene;
    const Eigen::Vector3d tip_a = AntennaKinematics::forward(actual) + slip_offset_m;
    const Eigen::Vector3d tip_c = T_camera_antenna * tip_a, joint_c = T_camera_antenna.translation();
    s.balls.push_back({tip_c, tip_radius_m});
    s.rods.push_back({joint_c, tip_c, rod_radius_m});
    if (distractor) s.boxes.push_back(*distractor);
    return render(s, camera, rng);
  }
};

/// An AntennaDriver over the world, scripted by pose index within `poses`.
struct FakeAntenna {
  AntennaWorld& world;
  std::vector<JointTarget> poses;
  std::map<std::size_t, Script> script;
  std::size_t moves = 0;

  MoveResult move_to(const JointTarget& t) {
    ++moves;
    world.slip_offset_m.setZero();
    world.distractor.reset();
    Script what = Script::Normal;
    for (std::size_t i = 0; i < poses.size(); ++i)
      if (poses[i].pan_rad == t.pan_rad && poses[i].tilt_rad == t.tilt_rad && poses[i].extension_m == t.extension_m &&
          script.count(i))
        what = script.at(i);
    switch (what) {
      case Script::Blocked:
        world.actual = {t.pan_rad, t.tilt_rad, t.extension_m * 0.5};
        return MoveResult::blocked(t.extension_m * 0.5);
      case Script::Fault:
        return MoveResult::fault("scripted: encoder timeout");
      case Script::Slipped:  // claims Reached, but the tip is elsewhere
        world.actual = t;
        world.slip_offset_m = Eigen::Vector3d(0.04, -0.03, 0.02);
        return MoveResult::reached();
      case Script::Passerby:  // reaches, but something else moves into view in that frame
        world.distractor = AaBox{{-0.35, -0.1, 0.7}, {-0.2, 0.3, 0.8}};
        break;
      case Script::Normal:
        break;
    }
    world.actual = t;
    return MoveResult::reached();
  }
};
static_assert(AntennaDriver<FakeAntenna>);

/// A DepthSource over the world.
struct FakeCamera {
  const AntennaWorld& world;
  Rng rng{7};
  std::size_t frames = 0;
  Cloud<float> capture() {
    ++frames;
    return world.render_frame(rng);
  }
};

}  // namespace feeler::test
