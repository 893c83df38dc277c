// What the agent runs on every frame (paper II.C, II.G): Agent::perceive, the 1 cm voxel centroids of
// the points within the antenna's reach and above the ground, and Agent::look, which adds the gist of
// the whole frame in the same read; on the 640x480 Kinect-like frame.
#include <benchmark/benchmark.h>

#include <cmath>

#include <feeler/agent.hpp>
#include <feeler/cloud.hpp>

#include "kinect_frame.hpp"

namespace {

const feeler::Cloud<float>& frame() {
  static const feeler::Cloud<float> f = feeler::bench::kinect_frame(1);
  return f;
}

void counters(benchmark::State& state, const feeler::VoxelResult<float>& out) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * frame().size()));
  state.counters["kept"] = static_cast<double>(out.counts.kept);
  state.counters["voxels"] = static_cast<double>(out.centroids.size());
}

// The default agent: joint at the camera origin, 1 m reach, level ground at y = 0.3 m, 2 cm clearance.
void BM_agent_perceive(benchmark::State& state) {
  feeler::Agent<> agent;
  feeler::VoxelResult<float> out;
  for (auto _ : state) {
    out = agent.perceive(frame());
    benchmark::DoNotOptimize(out.centroids.data());
  }
  counters(state, out);
}
BENCHMARK(BM_agent_perceive)->Unit(benchmark::kMicrosecond);

// The same crop with the ground plane tilted by 5 degrees about x: a plane the agent's ground
// estimate may give. It costs what the level plane costs (the same arithmetic per block).
void BM_reach_above_tilted_ground(benchmark::State& state) {
  const float t = 5.0f * 3.14159265f / 180.0f;
  const feeler::ReachAboveGround<float> region{{{0, 0, 0}, 1.0f}, {{0, -std::cos(t), -std::sin(t)}, 0.3f}, 0.02f};
  feeler::VoxelGrid<float> grid({.leaf_size_m = 0.01f});
  feeler::VoxelResult<float> out;
  for (auto _ : state) {
    grid.downsample_into(frame(), region, out);
    benchmark::DoNotOptimize(out.centroids.data());
  }
  counters(state, out);
}
BENCHMARK(BM_reach_above_tilted_ground)->Unit(benchmark::kMicrosecond);

// Agent::look, what assess and traverse_step read a frame with: the gist of the whole frame and the
// object within reach, in one pass. Beside it, the two passes it replaces.
void BM_agent_look_gist_and_object(benchmark::State& state) {
  feeler::Agent<> agent;
  for (auto _ : state) benchmark::DoNotOptimize(agent.look(frame()).object.centroids.data());
  const auto& seen = agent.look(frame());
  counters(state, seen.object);
  state.counters["frame_voxels"] = static_cast<double>(seen.frame.voxels);
}
BENCHMARK(BM_agent_look_gist_and_object)->Unit(benchmark::kMicrosecond);

void BM_gist_then_perceive_two_passes(benchmark::State& state) {
  feeler::Agent<> agent;
  feeler::GistMeter<float> meter;
  feeler::VoxelResult<float> out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(meter.measure(frame()).value);
    out = agent.perceive(frame());
    benchmark::DoNotOptimize(out.centroids.data());
  }
  counters(state, out);
}
BENCHMARK(BM_gist_then_perceive_two_passes)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
