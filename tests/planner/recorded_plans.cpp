// Whole plans on objects from 1,000 to 50,000 points against digests recorded from the planner as it
// was before its cost was made linear in the points (the grid engine's pair loop and two comparison
// sorts): every target, its order, every cut with its reason, reach, conflict and score, bit for bit.
// The fixtures use only + - * / and sqrt (correctly rounded), so every machine draws the same points.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "feeler/planner.hpp"
#include "fixtures.hpp"

using namespace feeler;

namespace {

/// What a depth camera sees of a shrub, in A: the bumpy front half of an ellipsoid 0.9 m wide, 0.6 m
/// tall and 0.5 m deep standing on the ground 0.7 m ahead; denser as n grows, the object the same.
Cloud<float> shrub_shell(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  Cloud<float> out;
  while (out.size() < n) {
    const double a = test::uniform(g, -1, 1), b = test::uniform(g, -1, 1), c = test::uniform(g, -1, 1);
    const double r2 = a * a + b * b + c * c;
    if (r2 > 1 || r2 < 1e-4 || c > 0) continue;  // inside the ball, the half that faces the camera
    const double inv = 1 / std::sqrt(r2), u = a * inv, v = b * inv, w = c * inv;
    const double bump = 1 + 0.05 * (4 * v * v * v - 3 * v) * (2 * u * u - 1);
    const double h = 0.3 + 0.3 * v * bump;
    out.emplace_back(float(0.45 * u * bump), float(0.3 - h), float(0.95 + 0.25 * w * bump));
  }
  return out;
}

/// A see-through bush: points through a 0.5 x 0.4 x 0.3 m volume, denser low down.
Cloud<float> bush_volume(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  Cloud<float> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = test::uniform(g, 0, 1), b = test::uniform(g, 0, 1);
    const double x = test::uniform(g, -0.25, 0.25), z = test::uniform(g, 0.5, 0.8);
    out.emplace_back(float(x), float(0.3 - 0.4 * a * std::sqrt(b)), float(z));
  }
  return out;
}

/// A wall on a lattice of `step_m`: neighbours at exactly the radius and equal scores everywhere (ties).
Cloud<float> lattice_wall(float step_m) {
  Cloud<float> out;
  const int nx = int(0.6f / step_m), ny = int(0.4f / step_m);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) out.emplace_back(-0.3f + step_m * float(i), 0.3f - step_m * float(j), 0.8f);
  return out;
}

struct Digest {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  template <class T>
  void add(const T& v) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;
  }
  void add(const Point3<float>& p) {
    add(p.x());
    add(p.y());
    add(p.z());
  }
  void add(const JointTarget& j) {
    add(j.pan_rad);
    add(j.tilt_rad);
    add(j.extension_m);
  }
};

std::uint64_t digest(const Plan<float>& plan) {
  Digest d;
  d.add(plan.targets.size());
  for (const auto& t : plan.targets) {
    d.add(t.index);
    d.add(t.surface_point_A);
    d.add(t.position_A);
    d.add(t.joints);
    d.add(t.score);
    d.add(t.height_score);
    d.add(t.centroid_score);
    d.add(t.density_score);
  }
  d.add(plan.approach.has_value());
  if (plan.approach) d.add(*plan.approach);
  d.add(plan.cut.size());
  for (const auto& c : plan.cut) {
    d.add(c.index);
    d.add(c.point_A);
    d.add(c.score);
    d.add(int(c.reason));
    d.add(int(c.reach));
    d.add(c.conflict);
  }
  d.add(plan.centroid_A);
  d.add(plan.cutoff);
  d.add(plan.points.kept);
  return d.h;
}

struct Case {
  const char* name;
  Cloud<float> (*object)();
  float confidence;
  std::uint64_t digest;
};

template <std::size_t N>
Cloud<float> shrub() {
  return shrub_shell(N, 11);
}
template <std::size_t N>
Cloud<float> bush() {
  return bush_volume(N, 12);
}
Cloud<float> wall_1cm() { return lattice_wall(0.01f); }
Cloud<float> wall_4mm() { return lattice_wall(0.004f); }
Cloud<float> wall_2mm() { return lattice_wall(0.002f); }

}  // namespace

TEST_CASE("plans from 1,000 to 50,000 points equal the recorded ones, bit for bit") {
  const Case cases[] = {
      {"shrub 1k, c 0", shrub<1000>, 0.0f, 0x91206cd3aed395b0ull},
      {"shrub 1k, c 0.6", shrub<1000>, 0.6f, 0x07c527acdb56a8ffull},
      {"shrub 10k, c 0", shrub<10000>, 0.0f, 0x2e02ad3ff41cec07ull},
      {"shrub 10k, c 0.6", shrub<10000>, 0.6f, 0x8d38341b591547a5ull},
      {"shrub 50k, c 0", shrub<50000>, 0.0f, 0x2b99f017fe686aa7ull},
      {"shrub 50k, c 0.6", shrub<50000>, 0.6f, 0x6c3e0cfe52e1d99bull},
      {"bush 1k, c 0", bush<1000>, 0.0f, 0x1cb7d89e06c5fa38ull},
      {"bush 10k, c 0.6", bush<10000>, 0.6f, 0x0c22be307fca4cfcull},
      {"bush 50k, c 0", bush<50000>, 0.0f, 0x568bd8c6bfcc7ca0ull},
      {"wall 1 cm, c 0", wall_1cm, 0.0f, 0x95a9e65a035976c5ull},
      {"wall 4 mm, c 0", wall_4mm, 0.0f, 0xd93361875e3540f6ull},
      {"wall 4 mm, c 0.7", wall_4mm, 0.7f, 0x4ecc11faf3aa3de3ull},
      {"wall 2 mm, c 0", wall_2mm, 0.0f, 0x495797fdfaeda723ull},
  };
  const HapticPlanner<float> planner;
  const bool print = std::getenv("FEELER_PRINT_PLAN_DIGESTS") != nullptr;
  for (const Case& c : cases) {
    const Plan<float> plan = planner.plan(c.object(), c.confidence);
    const std::uint64_t got = digest(plan);
    if (print) std::printf("%s: 0x%016llxull (%zu targets)\n", c.name, (unsigned long long)got, plan.targets.size());
    INFO(std::string(c.name));
    CHECK(!plan.targets.empty());  // a digest of an empty plan would check little
    CHECK(got == c.digest);
  }
}
