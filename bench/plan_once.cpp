// One plan of the scaling benchmark's shrub (bench/scaling.cpp) at N points, for instruction counts
// that repeat under load: valgrind --tool=callgrind build/x/bench/bench_plan_once 50000, then
// callgrind_annotate --inclusive=yes on its output, the line of HapticPlanner<float>::plan.
#include <feeler/core/random.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include <feeler/planner.hpp>

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 50000;
  feeler::SplitMix64 g{42};  // bench/scaling.cpp's shrub, in A
  feeler::Cloud<float> object;
  while (object.size() < n) {
    const double u = g.uniform() * 2 - 1, phi = std::numbers::pi * g.uniform();
    const double s = std::sqrt(1 - u * u), bump = 1 + 0.05 * std::sin(40 * u) * std::cos(13 * phi);
    const double x = 0.45 * s * std::cos(phi) * bump, y = -0.3 * u * bump, z = 1.0 - 0.25 * s * std::sin(phi) * bump;
    object.emplace_back(float(x), float(y), float(z));
  }
  const feeler::Plan<float> plan = feeler::HapticPlanner<float>{}.plan(object, 0.5f);
  std::printf("%zu points: %zu targets, %zu cut\n", n, plan.targets.size(), plan.cut.size());
}
