// Seeded procedural objects for the paper's experiments (III, Figs. 6, 8, 11).
// The same kind with another seed is "the same object from another approach": size, density and
// pose vary.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/sim/detail/generators.hpp"
#include "feeler/sim/object_kind.hpp"
#include "feeler/sim/world.hpp"

namespace feeler::sim {

/// Where an object stands: its base centre on the ground at (x_m, 0, z_m) of the world frame,
/// turned by yaw_rad about the vertical (on top of the seeded turn).
struct Placement {
  double x_m = 0;
  double z_m = 0;
  double yaw_rad = 0;
};

struct SimObject {
  ObjectKind kind = ObjectKind::Wall;
  std::uint64_t seed = 0;
  bool traversable = false;  ///< ground truth: can the robot drive through it
  std::vector<Body> bodies;  ///< world frame

  Aabb bounds() const {
    Aabb box{Eigen::Vector3d::Constant(1e300), Eigen::Vector3d::Constant(-1e300), true};
    for (const auto& b : bodies) box.extend(sim::bounds(b.shape));
    return box;
  }
};

/// Object `kind` from `seed`; the same (kind, seed, placement) gives the same object.
inline SimObject make_object(ObjectKind kind, std::uint64_t seed, const Placement& placement = {}) {
  FEELER_CHECK(static_cast<std::size_t>(kind) < kAllObjectKinds.size(), "sim::make_object", "unknown ObjectKind");
  FEELER_CHECK(std::isfinite(placement.x_m) && std::isfinite(placement.z_m) && std::isfinite(placement.yaw_rad),
               "sim::make_object", "placement must be finite");
  detail::Builder b{detail::Rng::derived(seed, static_cast<std::uint64_t>(kind) + 1), {}};
  const double jitter = detail::yaw_jitter_rad(kind);
  const double turn = placement.yaw_rad + b.u(-jitter, jitter);
  detail::generate(kind, b);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(placement.x_m, 0, placement.z_m)).rotate(detail::yaw(turn));
  SimObject obj{kind, seed, is_traversable(kind), {}};
  obj.bodies.reserve(b.bodies.size());
  for (const auto& body : b.bodies) obj.bodies.push_back({transformed(body.shape, T), body.material, false});
  return obj;
}

}  // namespace feeler::sim
