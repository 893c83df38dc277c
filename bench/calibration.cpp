// Calibration stages (paper II.B): background build + foreground extraction on a cropped and on a
// full Kinect-like frame, sphere RANSAC on a tip with 30% outliers, rigid fit on 50 pairs.
// PCL figures on the same kind of input (issue 5): OctreePointCloudChangeDetector 5.3 ms cropped,
// 74 ms full frame; SACSegmentation SACMODEL_SPHERE 0.29 ms; Eigen::umeyama about 1 us.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include <feeler/calibration.hpp>
#include <feeler/cloud.hpp>

#include "kinect_frame.hpp"

namespace {

using feeler::Cloud;
using feeler::Point3;

const feeler::Sphere<float> reach{.center = {0, 0, 0}, .radius_m = 1.0f};

/// A 2 cm tip at 0.6 m seen from the origin: its camera-facing cap, Kinect-noisy (~290 points
/// at 640x480), appended to a frame as the antenna would add it.
Cloud<float> tip_points(feeler::SplitMix64& rng, const Eigen::Vector3d& c, double r, std::size_t n) {
  Cloud<float> out;
  while (out.size() < n) {
    // Every draw into a local (here and below): the order of a call's arguments is unspecified.
    const double uz = rng.normal(), uy = rng.normal(), ux = rng.normal();
    const Eigen::Vector3d u = Eigen::Vector3d(ux, uy, uz).normalized();
    const Eigen::Vector3d p = c + r * u;
    if (u.dot(p) >= 0) continue;
    const double sigma = 0.0012 + 0.0019 * (p.z() - 0.4) * (p.z() - 0.4);
    out.push_back((p * (1 + sigma * rng.normal() / p.z())).cast<float>());
  }
  return out;
}

struct FramePair {
  Cloud<float> background, frame;
};

const FramePair& cropped_pair() {
  static const FramePair p = [] {
    FramePair out{feeler::crop(feeler::bench::kinect_frame(1), reach).points,
                  feeler::crop(feeler::bench::kinect_frame(2), reach).points};
    feeler::SplitMix64 rng{3};
    for (const auto& q : tip_points(rng, {0.1, 0.0, 0.6}, 0.02, 290)) out.frame.push_back(q);
    return out;
  }();
  return p;
}

const FramePair& full_pair() {
  static const FramePair p = [] {
    FramePair out{feeler::bench::kinect_frame(1), feeler::bench::kinect_frame(2)};
    feeler::SplitMix64 rng{3};
    const auto tip = tip_points(rng, {0.1, 0.0, 0.6}, 0.02, 290);
    for (std::size_t i = 0; i < tip.size(); ++i) out.frame[100000 + i] = tip[i];  // keep 307,200 points
    return out;
  }();
  return p;
}

void per_point(benchmark::State& state, std::size_t points) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points));
  state.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(points) * state.iterations(),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["points"] = static_cast<double>(points);
}

// Build the background from one frame and extract the foreground of the next: the work PCL's
// change detector does per call (it builds both octrees).
void background_and_foreground(benchmark::State& state, const FramePair& pair, float max_depth_m) {
  feeler::BackgroundModel<float> model({.max_depth_m = max_depth_m});
  feeler::Foreground<float> fg;
  for (auto _ : state) {
    model.learn(pair.background);
    model.foreground_into(pair.frame, fg);
    benchmark::DoNotOptimize(fg.points.data());
  }
  per_point(state, pair.background.size() + pair.frame.size());
  state.counters["background_voxels"] = static_cast<double>(model.voxels());
  state.counters["foreground_points"] = static_cast<double>(fg.points.size());
}

void BM_background_build_and_foreground_cropped(benchmark::State& state) {
  background_and_foreground(state, cropped_pair(), 1.5f);
}
BENCHMARK(BM_background_build_and_foreground_cropped)->Unit(benchmark::kMicrosecond);

void BM_background_build_and_foreground_full_frame(benchmark::State& state) {
  background_and_foreground(state, full_pair(), 4.0f);  // everything finite, wall at 3 m included
}
BENCHMARK(BM_background_build_and_foreground_full_frame)->Unit(benchmark::kMicrosecond);

// The calibrator's real input: the full frame with the paper's depth filter (default d = 1.5 m)
// fused into the same pass.
void BM_background_build_and_foreground_full_frame_depth_1_5m(benchmark::State& state) {
  background_and_foreground(state, full_pair(), 1.5f);
}
BENCHMARK(BM_background_build_and_foreground_full_frame_depth_1_5m)->Unit(benchmark::kMicrosecond);

void foreground_only(benchmark::State& state, const FramePair& pair, float max_depth_m) {
  feeler::BackgroundModel<float> model({.max_depth_m = max_depth_m});
  model.learn(pair.background);
  feeler::Foreground<float> fg;
  for (auto _ : state) {
    model.foreground_into(pair.frame, fg);
    benchmark::DoNotOptimize(fg.points.data());
  }
  per_point(state, pair.frame.size());
  state.counters["foreground_points"] = static_cast<double>(fg.points.size());
}

void BM_foreground_only_cropped(benchmark::State& state) { foreground_only(state, cropped_pair(), 1.5f); }
BENCHMARK(BM_foreground_only_cropped)->Unit(benchmark::kMicrosecond);

void BM_foreground_only_full_frame(benchmark::State& state) { foreground_only(state, full_pair(), 4.0f); }
BENCHMARK(BM_foreground_only_full_frame)->Unit(benchmark::kMicrosecond);

// ---- sphere RANSAC --------------------------------------------------------------------------

const Eigen::Vector3d kTip(0.05, -0.04, 0.85);

/// ~1,000 points: 700 on a 2 cm tip's visible cap (Kinect noise), 300 uniform in a 20 cm cube.
const Cloud<float>& tip_cloud() {
  static const Cloud<float> c = [] {
    feeler::SplitMix64 rng{5};
    Cloud<float> out = tip_points(rng, kTip, 0.02, 700);
    for (int i = 0; i < 300; ++i) {
      const double z = 2 * rng.uniform() - 1, y = 2 * rng.uniform() - 1, x = 2 * rng.uniform() - 1;
      out.push_back((kTip + 0.1 * Eigen::Vector3d(x, y, z)).cast<float>());
    }
    for (std::size_t i = out.size(); i > 1; --i) std::swap(out[i - 1], out[rng.next() % i]);
    return out;
  }();
  return c;
}

void sphere_ransac(benchmark::State& state, const feeler::SphereModel<float>::Settings& settings) {
  const feeler::Ransac ransac;  // 5 mm band, confidence 0.99, refit on the inliers
  std::uint64_t seed = 0;
  double error_sum_m = 0, radius_error_sum_m = 0, iterations = 0;
  std::size_t found = 0;
  for (auto _ : state) {
    const auto r = feeler::find_sphere(tip_cloud(), settings, ransac, ++seed);
    benchmark::DoNotOptimize(r.model);
    if (r.found()) {
      ++found;
      error_sum_m += (r.model->center.cast<double>() - kTip).norm();
      radius_error_sum_m += std::abs(double(r.model->radius_m) - 0.02);
    }
    iterations += double(r.iterations);
  }
  per_point(state, tip_cloud().size());
  state.counters["found_share"] = double(found) / double(state.iterations());
  state.counters["centre_error_mm"] = found ? 1e3 * error_sum_m / double(found) : -1;
  state.counters["radius_error_mm"] = found ? 1e3 * radius_error_sum_m / double(found) : -1;
  state.counters["hypotheses"] = iterations / double(state.iterations());
}

void BM_sphere_ransac_free_radius_1000pts_30pct_outliers(benchmark::State& state) {
  sphere_ransac(state, {.radius_min_m = 0.005f, .radius_max_m = 0.25f});
}
BENCHMARK(BM_sphere_ransac_free_radius_1000pts_30pct_outliers)->Unit(benchmark::kMicrosecond);

void BM_sphere_ransac_known_radius_1000pts_30pct_outliers(benchmark::State& state) {
  sphere_ransac(state, {.radius_min_m = 0.015f, .radius_max_m = 0.025f, .known_radius_m = 0.02f});
}
BENCHMARK(BM_sphere_ransac_known_radius_1000pts_30pct_outliers)->Unit(benchmark::kMicrosecond);

void BM_sphere_ransac_calibrator_tip_settings(benchmark::State& state) {
  sphere_ransac(state, feeler::Calibrator<float>().settings().tip);
}
BENCHMARK(BM_sphere_ransac_calibrator_tip_settings)->Unit(benchmark::kMicrosecond);

// ---- rigid fit ------------------------------------------------------------------------------

struct Pairs {
  Cloud<double> camera, antenna;
};

const Pairs& pairs_50() {
  static const Pairs p = [] {
    feeler::SplitMix64 rng{9};
    const Eigen::Isometry3d truth =
        Eigen::Translation3d(0.08, 0.1, 0.05) * Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 2, 3).normalized());
    Pairs out;
    for (int i = 0; i < 50; ++i) {
      const double az = 0.5 + 0.5 * rng.uniform(), ay = 0.4 * rng.uniform() - 0.2, ax = rng.uniform() - 0.5;
      const Eigen::Vector3d a(ax, ay, az);
      out.antenna.push_back(a);
      const double nz = rng.normal(), ny = rng.normal(), nx = rng.normal();
      out.camera.push_back(truth.inverse() * a + 3e-4 * Eigen::Vector3d(nx, ny, nz));
    }
    for (int i : {5, 17, 33}) out.camera[i] += Eigen::Vector3d(0.05, -0.04, 0.03);  // three bad tips
    return out;
  }();
  return p;
}

void rigid_fit(benchmark::State& state, bool reject_outliers) {
  const feeler::RigidFitter<double> fitter({.reject_outliers = reject_outliers});
  double rms = 0;
  for (auto _ : state) {
    const auto r = fitter.fit(pairs_50().camera, pairs_50().antenna);
    benchmark::DoNotOptimize(r.T_dst_src);
    rms = r.rms_m;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 50));
  state.counters["rms_mm"] = 1e3 * rms;
}

void BM_rigid_fit_50_pairs(benchmark::State& state) { rigid_fit(state, false); }
BENCHMARK(BM_rigid_fit_50_pairs)->Unit(benchmark::kMicrosecond);

void BM_rigid_fit_50_pairs_outlier_rejection(benchmark::State& state) { rigid_fit(state, true); }
BENCHMARK(BM_rigid_fit_50_pairs_outlier_rejection)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
