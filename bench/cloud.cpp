// Cloud operations on a 640x480 Kinect-like frame: per-point cost of each stage, and the
// front end every frame goes through (finite + 1 m crop + 1 cm voxel) in one fused pass.
#include <benchmark/benchmark.h>

#include <feeler/cloud.hpp>

#include "kinect_frame.hpp"

namespace {

const feeler::Cloud<float>& frame() {
  static const feeler::Cloud<float> f = feeler::bench::kinect_frame(1);
  return f;
}
const feeler::Sphere<float> reach{.center = {0, 0, 0}, .radius_m = 1.0f};
const feeler::Cloud<float>& cropped() {
  static const feeler::Cloud<float> c = feeler::crop(frame(), reach).points;
  return c;
}

void per_point(benchmark::State& state, std::size_t points) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points));
  state.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(points) * state.iterations(),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["points"] = static_cast<double>(points);
}

void BM_finite(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(feeler::finite(frame()));
  per_point(state, frame().size());
}
BENCHMARK(BM_finite)->Unit(benchmark::kMicrosecond);

void BM_crop_sphere_1m(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(feeler::crop(frame(), reach));
  per_point(state, frame().size());
}
BENCHMARK(BM_crop_sphere_1m)->Unit(benchmark::kMicrosecond);

void BM_voxel_1cm_full_frame(benchmark::State& state) {
  feeler::VoxelGrid<float> grid({.leaf_size_m = 0.01f});
  feeler::VoxelResult<float> out;
  for (auto _ : state) {
    grid.downsample_into(frame(), feeler::Everywhere{}, out);
    benchmark::DoNotOptimize(out.centroids.data());
  }
  per_point(state, frame().size());
  state.counters["voxels"] = static_cast<double>(out.centroids.size());
}
BENCHMARK(BM_voxel_1cm_full_frame)->Unit(benchmark::kMicrosecond);

// The gist's count (paper II.G): the same voxels as above, without their centroids.
void BM_voxel_count_1cm_full_frame(benchmark::State& state) {
  feeler::VoxelCounter<float> counter({.leaf_size_m = 0.01f});
  feeler::VoxelCount out;
  for (auto _ : state) benchmark::DoNotOptimize(out = counter.count(frame()));
  per_point(state, frame().size());
  state.counters["voxels"] = static_cast<double>(out.voxels);
}
BENCHMARK(BM_voxel_count_1cm_full_frame)->Unit(benchmark::kMicrosecond);

void BM_voxel_1cm_cropped(benchmark::State& state) {
  feeler::VoxelGrid<float> grid({.leaf_size_m = 0.01f});
  feeler::VoxelResult<float> out;
  for (auto _ : state) {
    grid.downsample_into(cropped(), feeler::Everywhere{}, out);
    benchmark::DoNotOptimize(out.centroids.data());
  }
  per_point(state, cropped().size());
  state.counters["voxels"] = static_cast<double>(out.centroids.size());
}
BENCHMARK(BM_voxel_1cm_cropped)->Unit(benchmark::kMicrosecond);

// The target: raw frame -> voxel centroids of the reachable points, <= 0.4 ms.
void BM_front_end_finite_crop_voxel(benchmark::State& state) {
  feeler::VoxelGrid<float> grid({.leaf_size_m = 0.01f});
  feeler::VoxelResult<float> out;
  for (auto _ : state) {
    grid.downsample_into(frame(), reach, out);
    benchmark::DoNotOptimize(out.centroids.data());
  }
  per_point(state, frame().size());
  state.counters["kept"] = static_cast<double>(out.counts.kept);
  state.counters["voxels"] = static_cast<double>(out.centroids.size());
}
BENCHMARK(BM_front_end_finite_crop_voxel)->Unit(benchmark::kMicrosecond);

void BM_radius_thin_1cm_cropped(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(feeler::radius_thin(cropped(), 0.01f));
  per_point(state, cropped().size());
}
BENCHMARK(BM_radius_thin_1cm_cropped)->Unit(benchmark::kMillisecond);

void BM_radius_counts_5cm_object(benchmark::State& state) {
  static const feeler::Cloud<float> object = feeler::voxel_downsample(cropped(), 0.01f).centroids;
  for (auto _ : state) benchmark::DoNotOptimize(feeler::radius_neighbor_counts(object, 0.05f));
  per_point(state, object.size());
}
BENCHMARK(BM_radius_counts_5cm_object)->Unit(benchmark::kMillisecond);

void BM_radius_counts_5cm_object_kdtree(benchmark::State& state) {
  static const feeler::Cloud<float> object = feeler::voxel_downsample(cropped(), 0.01f).centroids;
  for (auto _ : state) benchmark::DoNotOptimize(feeler::radius_neighbor_counts_kdtree(object, 0.05f));
  per_point(state, object.size());
}
BENCHMARK(BM_radius_counts_5cm_object_kdtree)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
