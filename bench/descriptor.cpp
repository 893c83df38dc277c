// The line-histogram descriptor (paper II.C, 16 x 14 grid) against object size, 1k to 300k points; the issue's
// target is a 20,000-point object under 100 us on one core. Also the fixed window, the run-time-sized grid, a
// double cloud and a non-contiguous (row-major Eigen) cloud at 20k. The local-geometry descriptor from 100 to
// 50,000 points (targets: 500 points under 0.3 ms, 5,000 under 2 ms) and on simulated Kinect and LiDAR views.
#include <benchmark/benchmark.h>
#include <feeler/core/random.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>

#include <feeler/agent/object_region.hpp>
#include <feeler/cloud/voxel_grid.hpp>
#include <feeler/descriptor.hpp>
#include <feeler/sim.hpp>

namespace {

/// A shrub seen by the depth camera, in C: the bumpy front of an ellipsoid 0.9 m wide and 0.6 m tall, 1 m ahead,
/// plus 1% invalid (NaN) pixels so the finite check is on the measured path.
template <class S>
feeler::Cloud<S> shrub(std::size_t n) {
  feeler::SplitMix64 g{42};
  feeler::Cloud<S> out;
  out.reserve(n);
  while (out.size() < n) {
    const double u = g.uniform() * 2 - 1, phi = std::numbers::pi * g.uniform();
    const double s = std::sqrt(1 - u * u), bump = 1 + 0.05 * std::sin(40 * u) * std::cos(13 * phi);
    const double x = 0.45 * s * std::cos(phi) * bump, y = -0.3 * u * bump, z = 1.0 - 0.25 * s * std::sin(phi) * bump;
    if (g.uniform() < 0.01) {
      out.emplace_back(S(x), std::numeric_limits<S>::quiet_NaN(), S(z));
    } else {
      out.emplace_back(S(x), S(y), S(z));
    }
  }
  return out;
}

void per_point(benchmark::State& state, std::size_t points) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points));
  state.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(points) * state.iterations(),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Object sizes from 1k to 300k points, 20k (the target) included explicitly.
void sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t n : {1000, 2000, 5000, 10000, 20000, 50000, 100000, 200000, 300000}) b->Arg(n);
}

template <class Histogram, class S>
void run(benchmark::State& state, const Histogram& histogram) {
  const auto cloud = shrub<S>(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    auto r = histogram.compute(cloud);
    benchmark::DoNotOptimize(r.descriptor.data());
    benchmark::ClobberMemory();
  }
  per_point(state, cloud.size());
}

void BM_descriptor_bbox(benchmark::State& state) { run<feeler::LineHistogram<>, float>(state, {}); }
BENCHMARK(BM_descriptor_bbox)->Apply(sizes);

void BM_descriptor_fixed_window(benchmark::State& state) {
  run<feeler::LineHistogram<16, 14, feeler::FixedWindow>, float>(state, {});
}
BENCHMARK(BM_descriptor_fixed_window)->Apply(sizes);

void BM_descriptor_dynamic(benchmark::State& state) { run<feeler::DynamicLineHistogram<>, float>(state, {}); }
BENCHMARK(BM_descriptor_dynamic)->Arg(20000);

void BM_descriptor_double(benchmark::State& state) { run<feeler::LineHistogram<>, double>(state, {}); }
BENCHMARK(BM_descriptor_double)->Arg(20000);

// Row-major storage is not contiguous per point: every point goes through the traits.
void BM_descriptor_row_major(benchmark::State& state) {
  const auto pts = shrub<float>(static_cast<std::size_t>(state.range(0)));
  Eigen::Matrix<float, 3, Eigen::Dynamic, Eigen::RowMajor> cloud(3, static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) cloud.col(static_cast<Eigen::Index>(i)) = pts[i];
  const feeler::LineHistogram<> histogram;
  for (auto _ : state) {
    auto r = histogram.compute(cloud);
    benchmark::DoNotOptimize(r.descriptor.data());
    benchmark::ClobberMemory();
  }
  per_point(state, pts.size());
}
BENCHMARK(BM_descriptor_row_major)->Arg(20000);

// The shrub moved into the levelled ground frame the Descriptor concept specifies (camera 0.3 m up).
feeler::Cloud<float> ground_shrub(std::size_t n) {
  auto c = shrub<float>(n);
  for (auto& p : c) p.y() -= 0.3f;
  return c;
}

void BM_local_geometry(benchmark::State& state) {
  const auto cloud = ground_shrub(static_cast<std::size_t>(state.range(0)));
  const feeler::LocalGeometry descriptor;
  std::vector<float> out(descriptor.layout().dimension);
  for (auto _ : state) {
    descriptor.describe(cloud, std::span<float>(out));
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  per_point(state, cloud.size());
}
BENCHMARK(BM_local_geometry)
    ->Arg(100)
    ->Arg(200)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(5000)
    ->Arg(10000)
    ->Arg(20000)
    ->Arg(50000);

// Every point a neighbourhood, no voxels: the exact computation the tests use as the reference.
void BM_local_geometry_exact(benchmark::State& state) {
  const auto cloud = ground_shrub(static_cast<std::size_t>(state.range(0)));
  feeler::LocalGeometry::Settings s;
  s.leaf_fraction = 0;
  const feeler::LocalGeometry descriptor(s);
  std::vector<float> out(descriptor.layout().dimension);
  for (auto _ : state) {
    descriptor.describe(cloud, std::span<float>(out));
    benchmark::DoNotOptimize(out.data());
  }
  per_point(state, cloud.size());
}
BENCHMARK(BM_local_geometry_exact)->Arg(500)->Arg(5000);

// Objects as the simulated sensors see them: a Kinect view of a shrub (1 cm voxels in reach) and a VLP-16 view
// of a car.
void BM_local_geometry_views(benchmark::State& state) {
  using namespace feeler;
  Cloud<float> cloud;
  if (state.range(0) == 0) {
    const sim::Scene scene = sim::make_scene_view(sim::ObjectKind::Shrub, 3, 0);
    const Cloud<float> frame = sim::DepthCamera().render(scene.world, scene.T_world_camera, 3);
    VoxelGrid<float> voxels({.leaf_size_m = 0.01f});
    const ReachAboveGround<float> region{{Point3<float>(0.05f, 0.1f, 0), 1.0f}, GroundPlane<float>::level(0.3f), 0.02f};
    cloud = voxels.downsample(frame, region).centroids;
    for (auto& p : cloud) p.y() -= 0.3f;
    state.SetLabel("kinect shrub");
  } else {
    cloud = sim::lidar_view(sim::ObjectKind::CarBody, 3, 0, sim::LidarSettings::vlp16()).segment;
    state.SetLabel("vlp16 car");
  }
  const LocalGeometry descriptor;
  std::vector<float> out(descriptor.layout().dimension);
  for (auto _ : state) {
    descriptor.describe(cloud, std::span<float>(out));
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points"] = static_cast<double>(cloud.size());
}
BENCHMARK(BM_local_geometry_views)->Arg(0)->Arg(1);

void BM_concatenation(benchmark::State& state) {
  const auto cloud = ground_shrub(static_cast<std::size_t>(state.range(0)));
  const feeler::Concatenation<feeler::LineHistogram<>, feeler::LocalGeometry> descriptor{feeler::LineHistogram<>(),
                                                                                         feeler::LocalGeometry()};
  std::vector<float> out(descriptor.layout().dimension);
  for (auto _ : state) {
    descriptor.describe(cloud, std::span<float>(out));
    benchmark::DoNotOptimize(out.data());
  }
  per_point(state, cloud.size());
}
BENCHMARK(BM_concatenation)->Arg(5000);

}  // namespace

BENCHMARK_MAIN();
