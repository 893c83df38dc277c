// The simulated world: rigid, bendable or dense-bendable primitives on a ground.
// Rigid stops the antenna and the robot, bendable stops neither, dense-bendable stops only the
// robot (the paper's flimsy canes, object B of Fig. 11).
//
// World frame W: x right, y down, z forward (the camera convention), origin on the ground below
// the robot's starting camera position; the ground is the plane y = 0 and height is -y.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/sim/ray.hpp"
#include "feeler/sim/shapes.hpp"

namespace feeler::sim {

enum class Material : unsigned char {
  Rigid,         ///< blocks the antenna and the robot (wall, rock, log, trunk)
  Bendable,      ///< the antenna and the robot pass (stems, leaves)
  DenseBendable  ///< the antenna passes, the robot gets stuck (canes too many to push through)
};

inline const char* to_string(Material m) {
  switch (m) {
    case Material::Rigid:
      return "rigid";
    case Material::Bendable:
      return "bendable";
    case Material::DenseBendable:
      return "dense bendable";
  }
  return "unknown";
}

inline bool blocks_antenna(Material m) { return m == Material::Rigid; }
inline bool blocks_robot(Material m) { return m != Material::Bendable; }

struct Body {
  Shape shape;
  Material material = Material::Rigid;
  /// The ground is seen by the camera but ignored by the antenna and the robot: the robot drives
  /// on it, and a probe target that noise puts just below it must not read as Blocked.
  bool ground = false;
};

/// Height of a world point above the ground.
inline double height_m(const Eigen::Vector3d& p_world) { return -p_world.y(); }

/// The ground plane y = 0 of the world frame, normal pointing up.
inline Body make_ground() { return {Plane{Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitY()}, Material::Rigid, true}; }

struct Hit {
  double t = 0;          ///< ray parameter of the crossing
  std::size_t body = 0;  ///< index into World::bodies
};

struct World {
  std::vector<Body> bodies;

  /// Adds bodies after checking their shapes (is_valid); push to `bodies` directly to skip the check.
  void add(Body b) {
    FEELER_CHECK(is_valid(b.shape), "sim::World::add",
                 "shape must be finite with positive sizes, unit axis or normal and an orthonormal rotation");
    bodies.push_back(std::move(b));
  }
  void add(const std::vector<Body>& bs) {
    for (const auto& b : bs) add(b);
  }

  /// First crossing with t in [t_min, t_max] among the bodies `accept(body)` keeps.
  template <class Accept>
  std::optional<Hit> first_hit(const Ray& ray, double t_min, double t_max, Accept&& accept) const {
    std::optional<Hit> best;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      if (!accept(bodies[i])) continue;
      const auto t = intersect(ray, bodies[i].shape, t_min);
      if (t && *t <= t_max && (!best || *t < best->t)) best = Hit{*t, i};
    }
    return best;
  }
};

}  // namespace feeler::sim
