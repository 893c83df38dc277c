// The line-histogram descriptor (paper II.C, 16 x 14 grid) against object size, 1k to 300k points; the issue's
// target is a 20,000-point object under 100 us on one core. Also the fixed window, the run-time-sized grid, a
// double cloud and a non-contiguous (row-major Eigen) cloud at 20k.
#include <feeler/core/random.hpp>
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numbers>

#include <feeler/descriptor.hpp>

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

}  // namespace

BENCHMARK_MAIN();
