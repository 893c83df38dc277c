// One seeded generator per object kind of paper III (Figs. 6, 8, 11).
// Sizes and counts are not in the paper: chosen to look like the photographs at ~0.7 m and to keep
// each object under ~200 primitives so a frame renders fast.
#pragma once

#include <cmath>
#include <numbers>

#include "feeler/sim/detail/builder.hpp"
#include "feeler/sim/object_kind.hpp"

namespace feeler::sim::detail {

constexpr double kPi = std::numbers::pi;

inline void make_wall(Builder& b) {
  const double w = b.u(1.2, 2.0), h = b.u(0.5, 0.9), t = b.u(0.08, 0.2);
  b.bodies.push_back({Box{at(0, h / 2, 0), Eigen::Matrix3d::Identity(), {w / 2, h / 2, t / 2}}, Material::Rigid});
}

inline void make_rock(Builder& b) {
  const double rz = b.u(0.15, 0.26), ry = b.u(0.12, 0.22), rx = b.u(0.18, 0.3);
  const Eigen::Vector3d r(rx, ry, rz);
  const Eigen::Vector3d c = at(0, r.y() * b.u(0.5, 0.8), 0);  // partly buried
  b.bodies.push_back({Ellipsoid{c, yaw(b.angle()), r}, Material::Rigid});
  const int lumps = b.rng.integer(1, 3);
  for (int i = 0; i < lumps; ++i) {
    const double a = b.angle();
    const Eigen::Vector3d lr = r * b.u(0.35, 0.6);
    const Eigen::Vector3d lc = at(std::cos(a) * r.x() * 0.7, lr.y() * 0.6, std::sin(a) * r.z() * 0.7);
    b.bodies.push_back({Ellipsoid{lc, yaw(b.angle()), lr}, Material::Rigid});
  }
}

inline void make_big_plant(Builder& b) {
  // Dense and rigid at the base (trunk, root ball, branches); foliage bends.
  const double trunk_h = b.u(0.35, 0.55), trunk_r = b.u(0.05, 0.08);
  b.cylinder(at(0, 0, 0), b.tilted(0, 0.08), trunk_h, trunk_r, Material::Rigid);
  b.bodies.push_back(
      {Ellipsoid{at(0, 0.02, 0), Eigen::Matrix3d::Identity(), {b.u(0.15, 0.22), b.u(0.08, 0.12), b.u(0.15, 0.22)}},
       Material::Rigid});
  const Eigen::Vector3d crown = at(0, trunk_h, 0);
  const int branches = b.rng.integer(4, 6);
  for (int i = 0; i < branches; ++i) {
    const double radius = b.u(0.015, 0.025), length = b.u(0.2, 0.35);
    b.stem(crown + at(0, -0.05, 0), b.tilted(0.7, 1.2), length, radius, Material::Rigid);
  }
  const double crown_r = b.u(0.28, 0.38);
  const int leaves = b.rng.integer(50, 70);
  for (int i = 0; i < leaves; ++i) {
    const double a = b.angle(), e = b.u(-0.3, 1.2), rr = crown_r * std::cbrt(b.u(0.2, 1.0));
    const Eigen::Vector3d p =
        crown + rr * Eigen::Vector3d(std::cos(a) * std::cos(e), -std::sin(e), std::sin(a) * std::cos(e));
    const double width = b.u(0.05, 0.08), length = b.u(0.08, 0.14);
    b.leaf(p, length, width, 0.006);
  }
}

inline void make_shrub(Builder& b, bool small) {
  const int stems = small ? b.rng.integer(8, 13) : b.rng.integer(14, 22);
  const double height = small ? b.u(0.15, 0.3) : b.u(0.3, 0.5);
  b.bush(at(0, 0, 0), stems, height, small ? b.u(0.04, 0.06) : b.u(0.05, 0.08), small ? 3 : 5);
}

inline void tall_plant(Builder& b, const Eigen::Vector3d& base, double height_m, int side_stems, int leaves) {
  const Eigen::Vector3d dir = b.tilted(0, 0.2);
  const Eigen::Vector3d top = b.stem(base, dir, height_m, b.u(0.005, 0.008));
  b.leaves_along(base, top, leaves, b.u(0.06, 0.09), 0.025);
  for (int i = 0; i < side_stems; ++i) {
    const Eigen::Vector3d from = base + (top - base) * b.u(0.3, 0.7);
    const double length = height_m * b.u(0.2, 0.4);
    const Eigen::Vector3d side_top = b.stem(from, b.tilted(0.4, 0.9), length, 0.004);
    b.leaves_along(from, side_top, 2, 0.06, 0.02);
  }
}

inline void make_tall_plants(Builder& b) {
  const int plants = b.rng.integer(3, 5);
  for (int i = 0; i < plants; ++i) {
    const double x = -0.25 + 0.5 * (i + b.u(0.2, 0.8)) / plants;
    const int leaves = b.rng.integer(6, 10), side_stems = b.rng.integer(0, 2);
    const double height = b.u(0.55, 0.9), z = b.u(-0.1, 0.1);
    tall_plant(b, at(x, 0, z), height, side_stems, leaves);
  }
}

inline void make_tall_plant(Builder& b) {
  const int leaves = b.rng.integer(12, 18), side_stems = b.rng.integer(2, 4);
  tall_plant(b, at(0, 0, 0), b.u(0.7, 1.0), side_stems, leaves);
}

inline void make_vertical_logs(Builder& b) {
  const int logs = b.rng.integer(3, 6);
  for (int i = 0; i < logs; ++i) {
    const double x = -0.25 + 0.5 * (i + 0.5) / logs + b.u(-0.03, 0.03);
    const double radius = b.u(0.04, 0.08), length = b.u(0.3, 0.6);
    const Eigen::Vector3d dir = b.tilted(0, 0.09);
    b.cylinder(at(x, 0, b.u(-0.08, 0.08)), dir, length, radius, Material::Rigid);
  }
}

inline void make_horizontal_logs(Builder& b) {
  const int bottom = b.rng.integer(2, 3), top = b.rng.integer(1, bottom - 1 + 1);
  const double r = b.u(0.05, 0.08);
  for (int row = 0; row < 2; ++row) {
    const int n = row == 0 ? bottom : top;
    for (int i = 0; i < n; ++i) {
      const double z = (i - 0.5 * (n - 1)) * 2.05 * r;  // side by side toward the robot
      const double ri = r * b.u(0.85, 1.15);
      const double len = b.u(0.6, 1.0);
      const Eigen::Vector3d axis = yaw(b.u(-0.15, 0.15)) * Eigen::Vector3d::UnitX();
      const Eigen::Vector3d c = at(b.u(-0.05, 0.05), ri + row * 1.7 * r, z);
      b.bodies.push_back({Cylinder{c, axis, ri, len / 2}, Material::Rigid});
    }
  }
}

inline void make_grass_tuft(Builder& b) {
  const int blades = b.rng.integer(25, 40);
  for (int i = 0; i < blades; ++i) {
    const Eigen::Vector3d dir = b.tilted(0.15, 0.7);
    const double len = b.u(0.25, 0.45);
    const Eigen::Vector3d base = b.on_ground(-0.06, 0.06, -0.06, 0.06);
    b.bodies.push_back(
        {Ellipsoid{base + dir * (0.5 * len), y_onto(dir), {b.u(0.004, 0.008), 0.5 * len, 0.002}}, Material::Bendable});
  }
}

inline void make_stump(Builder& b) {
  const double r = b.u(0.12, 0.2), h = b.u(0.25, 0.45);
  b.cylinder(at(0, 0, 0), b.tilted(0, 0.06), h, r, Material::Rigid);
  const int roots = b.rng.integer(2, 4);
  for (int i = 0; i < roots; ++i) {
    const double a = b.angle();
    b.bodies.push_back({Ellipsoid{at(std::cos(a) * r, 0.02, std::sin(a) * r), yaw(-a), {b.u(0.1, 0.18), 0.05, 0.05}},
                        Material::Rigid});
  }
  const int sprouts = b.rng.integer(3, 6);
  for (int i = 0; i < sprouts; ++i) {
    const double a = b.angle();
    const Eigen::Vector3d base = at(std::cos(a) * r * 0.6, h, std::sin(a) * r * 0.6);
    const double length = b.u(0.1, 0.25);
    const Eigen::Vector3d top = b.stem(base, b.tilted(0.1, 0.6), length, 0.003);
    b.leaves_along(base, top, 2, 0.04, 0.025);
  }
}

inline void make_shrub_patch(Builder& b) {
  // An extended patch of small shrubs, about as wide as the robot and 0.5 m deep, to drive through.
  const int bushes = b.rng.integer(4, 6);
  for (int i = 0; i < bushes; ++i) {
    const double height = b.u(0.15, 0.3);
    const int stems = b.rng.integer(5, 8);
    b.bush(b.on_ground(-0.3, 0.3, -0.25, 0.25), stems, height, 0.05, 3);
  }
}

inline void make_flimsy_canes(Builder& b) {
  const int canes = b.rng.integer(25, 40);
  for (int i = 0; i < canes; ++i) {
    const Eigen::Vector3d base = b.on_ground(-0.3, 0.3, -0.25, 0.25);
    const double radius = b.u(0.006, 0.01), length = b.u(0.6, 1.0);
    const Eigen::Vector3d top = b.stem(base, b.tilted(0, 0.25), length, radius, Material::DenseBendable);
    if (b.rng.chance(0.5)) b.leaves_along(base, top, 1, 0.06, 0.02);
  }
}

inline void make_twigs(Builder& b) {
  const int twigs = b.rng.integer(15, 25);
  for (int i = 0; i < twigs; ++i) {
    const Eigen::Vector3d base = b.on_ground(-0.3, 0.3, -0.2, 0.2);
    const double radius = b.u(0.002, 0.004), length = b.u(0.3, 0.6);
    const Eigen::Vector3d top = b.stem(base, b.tilted(0.1, 0.6), length, radius);
    b.leaves_along(base, top, 3, 0.02, 0.008);
  }
}

// ---- beyond the paper (sizes from common road and off-road scenes; not in the paper) ----

inline void make_fence(Builder& b) {
  const double width = b.u(3.0, 5.0), height = b.u(1.0, 1.5), post_r = b.u(0.04, 0.06);
  const int posts = static_cast<int>(std::ceil(width / b.u(1.5, 2.5))) + 1;
  for (int i = 0; i < posts; ++i)
    b.cylinder(at(-width / 2 + width * i / (posts - 1), 0, 0), upward(0, 0), height, post_r, Material::Rigid);
  if (b.rng.chance(0.5)) {  // rails
    const int rails = b.rng.integer(2, 3);
    for (int r = 0; r < rails; ++r) {
      const double h = height * (0.3 + 0.6 * r / std::max(1, rails - 1));
      b.bodies.push_back(
          {Box{at(0, h, post_r + 0.01), Eigen::Matrix3d::Identity(), {width / 2, 0.04, 0.01}}, Material::Rigid});
    }
  } else {  // pickets
    const double pitch = b.u(0.11, 0.16);
    for (double x = -width / 2; x < width / 2; x += pitch)
      b.bodies.push_back(
          {Box{at(x, 0.45 * height, post_r + 0.01), Eigen::Matrix3d::Identity(), {0.04, 0.45 * height, 0.01}},
           Material::Rigid});
  }
}

/// A wire-mesh fence (welded or chain link, as squares): posts, a top rail, wires a few millimetres thick, and
/// weeds grown up through its foot. Most thin rays pass between the wires; a beam returns from the nearest wire
/// or weed its footprint meets, far behind the mesh's front when it is turned, so the returns are rough, as the
/// real fences' beside roads and tracks are (docs/descriptors.md "The simulator as a proxy").
inline void make_mesh_fence(Builder& b) {
  const double width = b.u(2.5, 4.0), height = b.u(1.0, 1.6), post_r = b.u(0.03, 0.05);
  const int posts = static_cast<int>(std::ceil(width / b.u(2.0, 3.0))) + 1;
  for (int i = 0; i < posts; ++i)
    b.cylinder(at(-width / 2 + width * i / (posts - 1), 0, 0), upward(0, 0), height, post_r, Material::Rigid);
  b.cylinder(at(-width / 2, height, 0), Eigen::Vector3d::UnitX(), width, 0.02, Material::Rigid);
  const double pitch = b.u(0.06, 0.10), wire_r = b.u(0.0015, 0.003), plane = post_r + 0.005;
  for (double x = -width / 2 + pitch / 2; x < width / 2; x += pitch)
    b.cylinder(at(x, 0, plane), upward(0, 0), height, wire_r, Material::Rigid);
  for (double h = pitch; h < height; h += pitch)
    b.cylinder(at(-width / 2, h, plane), Eigen::Vector3d::UnitX(), width, wire_r, Material::Rigid);
  const int weeds = b.rng.integer(20, 35);
  for (int i = 0; i < weeds; ++i) {
    const Eigen::Vector3d base = b.on_ground(-width / 2, width / 2, plane - 0.2, plane + 0.2);
    const double radius = b.u(0.002, 0.004), length = b.u(0.2, 0.6);
    const Eigen::Vector3d dir = b.tilted(0, 0.4);
    const Eigen::Vector3d top = b.stem(base, dir, length, radius);
    const double leaf = b.u(0.05, 0.1);
    b.leaves_along(base, top, 1, leaf, 0.03);
  }
}

inline void make_car_body(Builder& b) {
  const double length = b.u(3.8, 4.6), width = b.u(1.7, 1.9), body_h = b.u(0.6, 0.8), clearance = b.u(0.18, 0.28);
  // Side-on to the robot: the car's length along x.
  b.bodies.push_back(
      {Box{at(0, clearance + body_h / 2, width / 2), Eigen::Matrix3d::Identity(), {length / 2, body_h / 2, width / 2}},
       Material::Rigid});
  b.bodies.push_back({Ellipsoid{at(b.u(-0.3, 0.1), clearance + body_h, width / 2),
                                Eigen::Matrix3d::Identity(),
                                {length * b.u(0.28, 0.34), b.u(0.4, 0.55), width * 0.45}},
                      Material::Rigid});
  for (double sx : {-1.0, 1.0})
    for (double sz : {0.1, width - 0.1})
      b.bodies.push_back(
          {Cylinder{at(sx * length * 0.32, 0.31, sz), Eigen::Vector3d::UnitZ(), 0.31, 0.1}, Material::Rigid});
}

inline void make_pole(Builder& b) {
  const double r = b.u(0.04, 0.12), h = b.u(2.0, 4.0);
  b.cylinder(at(0, 0, 0), b.tilted(0, 0.03), h, r, Material::Rigid);
  if (b.rng.chance(0.4))  // a sign
    b.bodies.push_back(
        {Box{at(0, h * b.u(0.6, 0.85), -r - 0.02), Eigen::Matrix3d::Identity(), {0.3, 0.25, 0.01}}, Material::Rigid});
}

inline void make_trunk(Builder& b) {
  const double r = b.u(0.12, 0.35), h = b.u(2.0, 3.0);
  const Eigen::Vector3d top = b.stem(at(0, 0, 0), b.tilted(0, 0.08), h, r, Material::Rigid);
  b.bodies.push_back(
      {Ellipsoid{at(0, 0.05, 0), Eigen::Matrix3d::Identity(), {r * 1.5, 0.1, r * 1.5}}, Material::Rigid});
  const int branches = b.rng.integer(2, 4);
  for (int i = 0; i < branches; ++i) {
    const Eigen::Vector3d from = at(0, 0, 0) + (top - at(0, 0, 0)) * b.u(0.55, 0.95);
    const double radius = r * b.u(0.2, 0.35), length = b.u(0.6, 1.2);
    b.stem(from, b.tilted(0.6, 1.2), length, radius, Material::Rigid);
  }
}

/// The ranges a hedge's depth and leaves are drawn from, metres.
struct HedgeShape {
  double depth_min_m, depth_max_m;
  double leaf_width_min_m, leaf_width_max_m, leaf_length_min_m, leaf_length_max_m;
};

/// A hedge of shape `s`. `front_of(u)`, of a uniform u in [0, 1), places each leaf at that share of the depth
/// behind the front face: a callable with its exponent written out, so the hedge's std::pow(u, 2.0) keeps the
/// rounding it always had.
template <class Front>
void make_hedge_shaped(Builder& b, const HedgeShape& s, Front front_of) {
  // Leaves fill the front of the hedge's volume more densely than its inside; thin twigs hold them.
  const double width = b.u(1.5, 3.0), height = b.u(0.8, 1.4), depth = b.u(s.depth_min_m, s.depth_max_m);
  const int twigs = b.rng.integer(12, 20);
  for (int i = 0; i < twigs; ++i) {
    const double radius = b.u(0.006, 0.012), length = height * b.u(0.7, 1.0);
    const Eigen::Vector3d dir = b.tilted(0, 0.4);
    const Eigen::Vector3d base = b.on_ground(-width / 2, width / 2, 0.1, depth);
    b.stem(base, dir, length, radius);
  }
  const int leaves = b.rng.integer(160, 180);
  for (int i = 0; i < leaves; ++i) {
    const double front = front_of(b.u(0, 1));
    const double leaf_w = b.u(s.leaf_width_min_m, s.leaf_width_max_m),
                 leaf_l = b.u(s.leaf_length_min_m, s.leaf_length_max_m), h = b.u(0.05, height),
                 x = b.u(-width / 2, width / 2);
    b.leaf(at(x, h, front * depth), leaf_l, leaf_w, 0.006);
  }
}

inline void make_hedge(Builder& b) {
  make_hedge_shaped(b, {0.5, 0.9, 0.06, 0.12, 0.1, 0.18}, [](double u) { return std::pow(u, 2.0); });
}

/// A hedge clipped to a dense face: as make_hedge, but shallower, with larger leaves packed toward its front
/// (over half of them within a tenth of its depth), so beams stop near the face rather than deep inside.
inline void make_clipped_hedge(Builder& b) {
  make_hedge_shaped(b, {0.4, 0.7, 0.10, 0.18, 0.15, 0.25}, [](double u) { return std::pow(u, 4.0); });
}

/// Low foliage at a tree's edge: drooping twigs from the ground and leaves, denser at the front than a shrub and
/// looser than a hedge. With `trunk`, the tree's rigid trunk stands 0.2-0.35 m behind the foliage's front, in the
/// robot's path, and its lowest limb reaches into the foliage; seen from the front it is mostly hidden.
inline void make_tree_edge(Builder& b, bool trunk) {
  const double width = b.u(1.0, 1.6), height = b.u(0.7, 1.1), depth = b.u(0.3, 0.5);
  const int twigs = b.rng.integer(10, 16);
  for (int i = 0; i < twigs; ++i) {
    const double radius = b.u(0.005, 0.01), length = height * b.u(0.6, 1.0);
    // named draws, in g++'s order of the arguments they were, so g++ and clang build the same twig
    const Eigen::Vector3d direction = b.tilted(0.1, 0.6);
    const Eigen::Vector3d base = b.on_ground(-width / 2, width / 2, 0.05, depth);
    b.stem(base, direction, length, radius);
  }
  const int leaves = b.rng.integer(120, 150);
  for (int i = 0; i < leaves; ++i) {
    const double front = std::pow(b.u(0, 1), 1.5);
    const double leaf_w = b.u(0.05, 0.09), leaf_l = b.u(0.08, 0.14), h = b.u(0.05, height),
                 x = b.u(-width / 2, width / 2);
    b.leaf(at(x, h, front * depth), leaf_l, leaf_w, 0.006);
  }
  if (!trunk) return;
  const double r = b.u(0.12, 0.2), behind = b.u(0.2, 0.35);
  const Eigen::Vector3d foot = at(b.u(-0.08, 0.08), 0, behind + r);
  const double trunk_length = b.u(1.5, 2.2);
  const Eigen::Vector3d trunk_direction = b.tilted(0, 0.05);
  const Eigen::Vector3d top = b.stem(foot, trunk_direction, trunk_length, r, Material::Rigid);
  const double limb_length = b.u(0.5, 0.8);
  const Eigen::Vector3d limb_direction = b.tilted(1.0, 1.3);
  const double limb_at = b.u(0.35, 0.5);
  b.stem(foot + (top - foot) * limb_at, limb_direction, limb_length, r * 0.3, Material::Rigid);
}

inline void make_grass_patch(Builder& b) {
  const double w = b.u(1.0, 2.0), d = b.u(0.8, 1.6), height = b.u(0.15, 0.45);
  const int blades = b.rng.integer(150, 200);
  for (int i = 0; i < blades; ++i) {
    const Eigen::Vector3d dir = b.tilted(0.05, 0.6);
    const double len = height * b.u(0.6, 1.2);
    const Eigen::Vector3d base = b.on_ground(-w / 2, w / 2, 0, d);
    b.bodies.push_back(
        {Ellipsoid{base + dir * (0.5 * len), y_onto(dir), {b.u(0.004, 0.008), 0.5 * len, 0.002}}, Material::Bendable});
  }
}

inline void generate(ObjectKind kind, Builder& b) {
  switch (kind) {
    case ObjectKind::Wall:
      return make_wall(b);
    case ObjectKind::Rock:
      return make_rock(b);
    case ObjectKind::BigPlant:
      return make_big_plant(b);
    case ObjectKind::Shrub:
      return make_shrub(b, false);
    case ObjectKind::SmallShrub:
      return make_shrub(b, true);
    case ObjectKind::TallPlants:
      return make_tall_plants(b);
    case ObjectKind::TallPlant:
      return make_tall_plant(b);
    case ObjectKind::VerticalLogs:
      return make_vertical_logs(b);
    case ObjectKind::HorizontalLogs:
      return make_horizontal_logs(b);
    case ObjectKind::NovelTraversable:
      return make_grass_tuft(b);
    case ObjectKind::NovelNonTraversable:
      return make_stump(b);
    case ObjectKind::ShrubPatch:
      return make_shrub_patch(b);
    case ObjectKind::FlimsyCanes:
      return make_flimsy_canes(b);
    case ObjectKind::Twigs:
      return make_twigs(b);
    case ObjectKind::Fence:
      return make_fence(b);
    case ObjectKind::CarBody:
      return make_car_body(b);
    case ObjectKind::Pole:
      return make_pole(b);
    case ObjectKind::Trunk:
      return make_trunk(b);
    case ObjectKind::Hedge:
      return make_hedge(b);
    case ObjectKind::GrassPatch:
      return make_grass_patch(b);
    case ObjectKind::FoliageEdge:
      return make_tree_edge(b, false);
    case ObjectKind::FoliageOverTrunk:
      return make_tree_edge(b, true);
    case ObjectKind::MeshFence:
      return make_mesh_fence(b);
    case ObjectKind::ClippedHedge:
      return make_clipped_hedge(b);
  }
}

/// How far the generator may turn the object about the vertical: walls and logs keep roughly
/// facing the robot (as in Fig. 6), round objects turn freely.
inline double yaw_jitter_rad(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::Wall:
    case ObjectKind::HorizontalLogs:
    case ObjectKind::Fence:
    case ObjectKind::MeshFence:
    case ObjectKind::CarBody:
    case ObjectKind::Hedge:
    case ObjectKind::ClippedHedge:
    case ObjectKind::FoliageEdge:
    case ObjectKind::FoliageOverTrunk:
      return 0.3;
    case ObjectKind::VerticalLogs:
      return 0.5;
    default:
      return kPi;
  }
}

}  // namespace feeler::sim::detail
