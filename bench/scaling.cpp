// Cost against input size for each stage (the scaling table of docs/performance.md), with the
// peak heap each stage's first call needs: frames of 10k to 1.2M points, memories of 1e2 to 1e6
// records, objects of 100 to 50,000 points. Peak memory comes from a counting operator new in this
// program: the most bytes live at once during one cold call (the stage's reusable buffers growing to
// size), above what was live before it; for a memory, the bytes it holds once loaded and the peak
// while loading (add_many).
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <new>
#include <numbers>

#include <feeler/agent.hpp>
#include <feeler/cloud.hpp>
#include <feeler/descriptor.hpp>
#include <feeler/memory.hpp>
#include <feeler/planner.hpp>

#include "kinect_frame.hpp"

namespace {
std::atomic<std::size_t> g_live{0}, g_peak{0};
}

void* operator new(std::size_t n) {
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  const std::size_t live = g_live += malloc_usable_size(p);
  std::size_t peak = g_peak.load();
  while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
  }
  return p;
}
void operator delete(void* p) noexcept {
  if (!p) return;
  g_live -= malloc_usable_size(p);
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

namespace {

using feeler::Cloud;

/// Peak bytes above the live bytes at the start, during f().
template <class F>
double peak_bytes(F&& f) {
  const std::size_t base = g_live.load();
  g_peak = base;
  f();
  return static_cast<double>(g_peak.load() - base);
}

/// A Kinect-like frame of about `points` pixels (the 640 x 480 frame's geometry at another resolution).
const Cloud<float>& frame_of(std::size_t points) {
  static std::map<std::size_t, Cloud<float>> cache;
  Cloud<float>& f = cache[points];
  if (f.empty()) {
    feeler::bench::FrameSpec spec;
    const double scale = std::sqrt(double(points) / (640.0 * 480.0));
    spec.width = int(std::lround(640 * scale)), spec.height = int(std::lround(480 * scale));
    spec.fx = spec.fy = 525 * scale, spec.cx = (spec.width - 1) / 2.0, spec.cy = (spec.height - 1) / 2.0;
    f = feeler::bench::kinect_frame(1, spec);
  }
  return f;
}

void frame_sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t n : {10000, 77000, 307200, 1228800}) b->Arg(n);
}

template <class Stage>
void frame_stage(benchmark::State& state, Stage stage) {
  const Cloud<float>& f = frame_of(static_cast<std::size_t>(state.range(0)));
  state.counters["peak_bytes"] = peak_bytes([&] { stage(f); });
  for (auto _ : state) stage(f);
  state.counters["points"] = static_cast<double>(f.size());
  state.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(f.size()) * state.iterations(),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_front_end(benchmark::State& state) {
  feeler::VoxelGrid<float> grid;
  feeler::VoxelResult<float> out;
  frame_stage(state, [&](const Cloud<float>& f) {
    grid.downsample_into(f, feeler::Sphere<float>{{0, 0, 0}, 1.0f}, out);
  });
}
BENCHMARK(BM_front_end)->Apply(frame_sizes)->Unit(benchmark::kMicrosecond);

void BM_gist(benchmark::State& state) {
  feeler::GistMeter<float> meter;
  frame_stage(state, [&](const Cloud<float>& f) { benchmark::DoNotOptimize(meter.measure(f).value); });
}
BENCHMARK(BM_gist)->Apply(frame_sizes)->Unit(benchmark::kMicrosecond);

void BM_agent_look(benchmark::State& state) {
  feeler::Agent<> agent;
  frame_stage(state, [&](const Cloud<float>& f) { benchmark::DoNotOptimize(agent.look(f).frame.voxels); });
}
BENCHMARK(BM_agent_look)->Apply(frame_sizes)->Unit(benchmark::kMicrosecond);

void BM_background_full_frame(benchmark::State& state) {
  const Cloud<float>& bg = frame_of(static_cast<std::size_t>(state.range(0)));
  feeler::BackgroundModel<float> model({.max_depth_m = std::nullopt});
  feeler::Foreground<float> fg;
  frame_stage(state, [&](const Cloud<float>& f) {
    model.learn(bg);
    model.foreground_into(f, fg);
  });
}
BENCHMARK(BM_background_full_frame)->Apply(frame_sizes)->Unit(benchmark::kMicrosecond);

/// Uniform descriptors of the line histogram's 56 values.
feeler::DescriptorLayout layout56() { return feeler::LineHistogram<>().layout(); }

void BM_recall(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const feeler::DescriptorLayout layout = layout56();
  std::vector<float> values(n * layout.dimension);
  feeler::SplitMix64 rng{n};
  for (float& v : values) v = rng.uniformf();
  std::vector<feeler::Label> labels(n);
  for (std::size_t i = 0; i < n; ++i) labels[i] = i % 2 ? feeler::Label::Traversable : feeler::Label::NotTraversable;
  std::unique_ptr<feeler::PaperMemory<>> memory;
  const std::size_t before = g_live.load();
  state.counters["loading_peak_bytes"] = peak_bytes([&] {
    memory = std::make_unique<feeler::PaperMemory<>>(layout);
    memory->add_many(values, labels, 0.0);
  });
  state.counters["memory_bytes"] = static_cast<double>(g_live.load() - before);  // what the loaded memory holds
  std::vector<float> query(layout.dimension);
  for (float& v : query) v = rng.uniformf();
  feeler::Recall recall;
  state.counters["peak_bytes"] = peak_bytes([&] { memory->recall_into(query, recall); });
  for (auto _ : state) memory->recall_into(query, recall);
  state.counters["ns_per_record"] = benchmark::Counter(static_cast<double>(n) * state.iterations(),
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_recall)->RangeMultiplier(10)->Range(100, 1000000)->Unit(benchmark::kMicrosecond);

/// A ground-standing shrub of n points in the levelled ground frame (as bench_descriptor's).
Cloud<float> shrub(std::size_t n) {
  feeler::SplitMix64 g{42};
  Cloud<float> out;
  while (out.size() < n) {
    const double u = g.uniform() * 2 - 1, phi = std::numbers::pi * g.uniform();
    const double s = std::sqrt(1 - u * u), bump = 1 + 0.05 * std::sin(40 * u) * std::cos(13 * phi);
    const double x = 0.45 * s * std::cos(phi) * bump, y = -0.3 * u * bump, z = 1.0 - 0.25 * s * std::sin(phi) * bump;
    out.emplace_back(float(x), float(y - 0.3), float(z));
  }
  return out;
}

void object_sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t n : {100, 1000, 5000, 20000, 50000}) b->Arg(n);
}

template <class D>
void describe(benchmark::State& state) {
  const Cloud<float> object = shrub(static_cast<std::size_t>(state.range(0)));
  D descriptor;
  std::vector<float> values(descriptor.layout().dimension);
  state.counters["peak_bytes"] = peak_bytes([&] { descriptor.describe(object, std::span<float>(values)); });
  for (auto _ : state) descriptor.describe(object, std::span<float>(values));
  state.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(object.size()) * state.iterations(),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void BM_line_histogram(benchmark::State& state) { describe<feeler::LineHistogram<>>(state); }
void BM_local_geometry(benchmark::State& state) { describe<feeler::RecommendedDescriptor>(state); }
BENCHMARK(BM_line_histogram)->Apply(object_sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_local_geometry)->Apply(object_sizes)->Unit(benchmark::kMicrosecond);

void BM_plan(benchmark::State& state) {
  Cloud<float> object = shrub(static_cast<std::size_t>(state.range(0)));
  for (auto& p : object) p.y() += 0.3f;  // back to the camera frame
  feeler::HapticPlanner<float> planner;
  const auto T = feeler::Isometry3<float>::Identity();
  state.counters["peak_bytes"] = peak_bytes([&] { benchmark::DoNotOptimize(planner.plan(object, T, 0.5f)); });
  for (auto _ : state) benchmark::DoNotOptimize(planner.plan(object, T, 0.5f));
  state.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(object.size()) * state.iterations(),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_plan)->Apply(object_sizes)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
