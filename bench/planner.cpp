// The haptic planner (paper II.E-F) on a 5,000-point object: the whole plan (scoring with radius
// counts, spacing, cutoff, ordering, shift, IK), and the density parcel alone, grid against nanoflann.
#include <benchmark/benchmark.h>
#include <feeler/core/random.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>

#include <feeler/cloud/neighbor_count.hpp>
#include <feeler/planner.hpp>

namespace {

/// What the depth camera sees of a shrub, in A: the bumpy front half of an ellipsoid 0.9 m wide,
/// 0.6 m tall and 0.5 m deep standing on the ground 0.7 m ahead, ~1.2 cm between points (the
/// density after the 1 cm voxel grid).
feeler::Cloud<float> shrub_surface(std::size_t n) {
  feeler::SplitMix64 g{42};
  feeler::Cloud<float> out;
  while (out.size() < n) {
    const double u = g.uniform() * 2 - 1, phi = std::numbers::pi * g.uniform();  // front half: z <= centre
    const double s = std::sqrt(1 - u * u), bump = 1 + 0.05 * std::sin(40 * u) * std::cos(13 * phi);
    const double x = 0.45 * s * std::cos(phi) * bump, h = 0.3 + 0.3 * u * bump,
                 z = 0.95 - 0.25 * s * std::sin(phi) * bump;
    out.emplace_back(float(x), float(0.3 - h), float(z));
  }
  return out;
}

/// A see-through bush: points scattered through a 0.5 x 0.4 x 0.3 m volume, denser low down.
feeler::Cloud<float> bush_volume(std::size_t n) {
  feeler::SplitMix64 g{7};
  feeler::Cloud<float> out;
  for (std::size_t i = 0; i < n; ++i) {
    // Every draw into a local: the order of a call's arguments, or an operator's operands, is unspecified.
    const double a = g.uniform(), b = g.uniform();
    const double h = 0.4 * a * std::sqrt(b);
    const double z = 0.5 + 0.3 * g.uniform(), x = -0.25 + 0.5 * g.uniform();
    out.emplace_back(float(x), float(0.3 - h), float(z));
  }
  return out;
}

void per_point(benchmark::State& state, std::size_t points) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points));
  state.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(points) * state.iterations(),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <feeler::Cloud<float> (*Object)(std::size_t)>
void BM_plan(benchmark::State& state) {
  const feeler::Cloud<float> object = Object(5000);
  const feeler::HapticPlanner<float> planner;  // paper / default settings
  const float confidence = float(state.range(0)) / 100.0f;
  feeler::Plan<float> plan;
  for (auto _ : state) {
    plan = planner.plan(object, confidence);
    benchmark::DoNotOptimize(plan.targets.data());
  }
  per_point(state, object.size());
  state.counters["targets"] = static_cast<double>(plan.targets.size());
  state.counters["too_close"] = static_cast<double>(plan.cut_count(feeler::CutReason::TooClose));
}
BENCHMARK_TEMPLATE(BM_plan, shrub_surface)->Arg(0)->Arg(90)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_plan, bush_volume)->Arg(0)->Arg(90)->Unit(benchmark::kMillisecond);

template <feeler::Cloud<float> (*Object)(std::size_t)>
void BM_density_grid(benchmark::State& state) {
  const feeler::Cloud<float> object = Object(5000);
  for (auto _ : state) benchmark::DoNotOptimize(feeler::detail::grid_radius_counts(object, 0.05f));
  per_point(state, object.size());
  const auto counts = feeler::radius_neighbor_counts(object, 0.05f);
  state.counters["max_neighbors"] = counts.max_count;
}
BENCHMARK_TEMPLATE(BM_density_grid, shrub_surface)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_density_grid, bush_volume)->Unit(benchmark::kMillisecond);

template <feeler::Cloud<float> (*Object)(std::size_t)>
void BM_density_nanoflann(benchmark::State& state) {
  const feeler::Cloud<float> object = Object(5000);
  for (auto _ : state) benchmark::DoNotOptimize(feeler::radius_neighbor_counts_kdtree(object, 0.05f));
  per_point(state, object.size());
}
BENCHMARK_TEMPLATE(BM_density_nanoflann, shrub_surface)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_density_nanoflann, bush_volume)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
