// The whole assessment (Agent::assess) with one thread against two (AgentSettings::execution,
// core/execution.hpp), on a real 640x480 Kinect frame when ../shared holds it, else on the synthetic
// frame: once planned (the recall is never trusted), once from memory (every recall is trusted). The
// default descriptor (local geometry) over a memory of 1,000 seeded records. Outputs are checked equal
// to one thread's before timing (tests/parallel checks them bit for bit). The _pool cases pass a ThreadPool
// (core/thread_pool.hpp), whose threads wait between loops, instead of starting them in each. BM_frame_pass times
// the frame pass alone.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <feeler/agent.hpp>
#include <feeler/cloud/frame_voxels.hpp>
#include <feeler/core/random.hpp>
#include <feeler/core/thread_pool.hpp>
#include <feeler/io/pcd.hpp>

#include "kinect_frame.hpp"

namespace {

std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("FEELER_SHARED_DIR")) return env;
  return std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "shared";
}

/// The milk-carton Kinect frame (a table top about 1 m ahead), or the synthetic frame without ../shared.
const feeler::Cloud<float>& frame() {
  static const feeler::Cloud<float> f = [] {
    const auto path = shared_dir() / "data" / "rgbd" / "kinect_milk_cartoon.pcd";
    if (std::filesystem::exists(path)) return feeler::io::read_pcd(path.string()).points;
    std::fprintf(stderr, "threads: %s not found (set FEELER_SHARED_DIR): the synthetic frame instead\n",
                 path.string().c_str());
    return feeler::bench::kinect_frame(1);
  }();
  return f;
}

/// Faults at the first move: the plan is made in full, nothing is learned, so every iteration is the same.
struct FaultingDriver {
  feeler::MoveResult move_to(const feeler::JointTarget&) { return feeler::MoveResult::fault("not probing here"); }
};

feeler::FixedThresholdAgent<> make_agent(bool from_memory, std::size_t threads) {
  feeler::AgentSettings s;
  // The frame is a table top: no ground where the settings put it, which the scene check rightly refuses to act
  // from memory on; the stages timed here are the agent's, so the check is off.
  s.scene_check.enabled = false;
  s.skip_confidence = from_memory ? 0.0f : 2.0f;  // > 1: never skip, always plan
  s.max_novelty = std::numeric_limits<float>::infinity();
  s.execution = feeler::Threads{threads};
  const feeler::LocalGeometry d;
  feeler::Memory<> memory(d.layout());
  feeler::SplitMix64 rng(9);
  std::vector<float> v(d.layout().dimension);
  for (int i = 0; i < 1000; ++i) {
    for (float& x : v) x = static_cast<float>(rng.uniform());
    memory.add(v, i % 2 ? feeler::Label::Traversable : feeler::Label::NotTraversable, 0.0);
  }
  return feeler::FixedThresholdAgent<>(s, d, std::move(memory));
}

/// `pooled`: through a ThreadPool of that many workers (core/thread_pool.hpp) instead of AgentSettings::execution.
void assess(benchmark::State& state, bool from_memory, bool pooled = false) {
  const auto threads = static_cast<std::size_t>(state.range(0));
  FaultingDriver driver;
  auto one = make_agent(from_memory, 1);
  auto agent = make_agent(from_memory, pooled ? 1 : threads);
  const feeler::ThreadPool pool(threads);
  auto run = [&] { return pooled ? agent.assess(frame(), driver, 0.0, pool) : agent.assess(frame(), driver); };
  const auto want = one.assess(frame(), driver);
  const auto got = run();
  if (got.descriptor != want.descriptor || got.voxels != want.voxels || got.plan.has_value() != !from_memory ||
      (got.plan && got.plan->targets.size() != want.plan->targets.size())) {
    state.SkipWithError("the threaded assessment differs from one thread's");
    return;
  }
  double perceive_s = 0, describe_s = 0, plan_s = 0;  // the stages' shares (Decision::times), per assessment
  for (auto _ : state) {
    const auto d = run();
    perceive_s += d.times.perceive_s, describe_s += d.times.describe_s, plan_s += d.times.plan_s;
  }
  const double per = 1e3 / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  state.counters["perceive_ms"] = perceive_s * per;
  state.counters["describe_ms"] = describe_s * per;
  state.counters["plan_ms"] = plan_s * per;
  state.counters["threads"] = static_cast<double>(threads);
  state.counters["voxels"] = static_cast<double>(got.voxels);
  state.counters["targets"] = got.plan ? static_cast<double>(got.plan->targets.size()) : 0.0;
}

void BM_assess_planned(benchmark::State& state) { assess(state, false); }
void BM_assess_from_memory(benchmark::State& state) { assess(state, true); }
BENCHMARK(BM_assess_planned)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_assess_from_memory)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_assess_planned_pool(benchmark::State& state) { assess(state, false, true); }
void BM_assess_from_memory_pool(benchmark::State& state) { assess(state, true, true); }
BENCHMARK(BM_assess_planned_pool)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_assess_from_memory_pool)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The frame pass alone (FrameVoxels::measure_into over the agent's region): one thread, or a pool of two. Its
/// output is checked against one thread's first.
void BM_frame_pass(benchmark::State& state) {
  const auto threads = static_cast<std::size_t>(state.range(0));
  const auto agent = make_agent(true, 1);
  const feeler::ThreadPool pool(threads);
  feeler::FrameVoxels<float> voxels;
  feeler::FrameVoxelsResult<float> one, out;
  voxels.measure_into(frame(), agent.region(), one);
  auto run = [&] {
    if (threads == 1)
      voxels.measure_into(frame(), agent.region(), out);
    else
      voxels.measure_into(frame(), agent.region(), out, pool);
  };
  run();
  if (out.frame.voxels != one.frame.voxels || out.object.centroids != one.object.centroids) {
    state.SkipWithError("the threaded frame pass differs from one thread's");
    return;
  }
  for (auto _ : state) {
    run();
    benchmark::DoNotOptimize(out.frame.voxels);
  }
  state.counters["object_voxels"] = static_cast<double>(out.object.centroids.size());
}
BENCHMARK(BM_frame_pass)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
