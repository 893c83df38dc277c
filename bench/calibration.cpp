// Calibration stages (paper II.B): background build + foreground extraction on a cropped and on a
// full Kinect-like frame, sphere RANSAC on a tip with 30% outliers, rigid fit on 50 pairs.
// PCL figures on the same kind of input: OctreePointCloudChangeDetector 5.3 ms cropped,
// 74 ms full frame; Eigen::umeyama about 1 us. PCL's SACSegmentation on the same tip cloud runs
// side by side with feeler in bench_calibration_pcl.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <feeler/calibration.hpp>
#include <feeler/cloud.hpp>

#include "kinect_frame.hpp"
#include "tip_cloud.hpp"

namespace {

using feeler::Cloud;
using feeler::Point3;

const feeler::Sphere<float> reach{.center = {0, 0, 0}, .radius_m = 1.0f};

using feeler::bench::tip_points;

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

using feeler::bench::kTip;
using feeler::bench::tip_cloud;

void sphere_ransac(benchmark::State& state, const feeler::SphereModel<float>::Settings& settings,
                   const feeler::Ransac& ransac = {}) {  // default: 5 mm band, confidence 0.99, refit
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

void BM_sphere_ransac_free_radius_fixed_1000_hypotheses(benchmark::State& state) {  // confidence 1
  sphere_ransac(state, {.radius_min_m = 0.005f, .radius_max_m = 0.25f}, feeler::Ransac({.confidence = 1}));
}
BENCHMARK(BM_sphere_ransac_free_radius_fixed_1000_hypotheses)->Unit(benchmark::kMicrosecond);

void BM_sphere_ransac_known_radius_1000pts_30pct_outliers(benchmark::State& state) {
  sphere_ransac(state, {.radius_min_m = 0.015f, .radius_max_m = 0.025f, .known_radius_m = 0.02f});
}
BENCHMARK(BM_sphere_ransac_known_radius_1000pts_30pct_outliers)->Unit(benchmark::kMicrosecond);

void BM_sphere_ransac_calibrator_tip_settings(benchmark::State& state) {
  sphere_ransac(state, feeler::Calibrator<float>().settings().tip);
}
BENCHMARK(BM_sphere_ransac_calibrator_tip_settings)->Unit(benchmark::kMicrosecond);

// Where sphere RANSAC's time goes, one part at a time on the same tip cloud: a
// minimal sample's draw and fit, a full inlier count of a good hypothesis, the early-exit count of
// the wrong hypotheses a run mostly draws, and the least-squares refit on the inliers.
const feeler::SphereModel<float>& tip_model() {
  // Static settings, not a temporary: g++ 12 at -O1 takes the empty optional's copy for a read of uninitialised
  // storage (-Wmaybe-uninitialized) and fails the checking build.
  static const feeler::SphereModelSettings<float> settings{};
  static const feeler::SphereModel<float> m(tip_cloud(), settings);
  return m;
}

void BM_sphere_minimal_sample_fit(benchmark::State& state) {
  std::mt19937_64 rng(1);
  std::array<std::uint32_t, 4> sample{};
  std::size_t fitted = 0;
  for (auto _ : state) {
    tip_model().draw_sample(rng, sample);
    const auto h = tip_model().fit(sample);
    benchmark::DoNotOptimize(h);
    fitted += h.has_value();
  }
  state.counters["fitted_share"] = double(fitted) / double(state.iterations());
}
BENCHMARK(BM_sphere_minimal_sample_fit);

const feeler::Sphere<float> tip_truth{kTip.cast<float>(), 0.02f};

void BM_sphere_count_inliers_full(benchmark::State& state) {  // no early exit: a hypothesis to keep
  std::size_t count = 0;
  for (auto _ : state) benchmark::DoNotOptimize(count = tip_model().count_inliers(tip_truth, 0.005, 0));
  per_point(state, tip_cloud().size());
  state.counters["inliers"] = double(count);
}
BENCHMARK(BM_sphere_count_inliers_full);

void BM_sphere_count_inliers_reference(benchmark::State& state) {  // distance() per point, as before
  std::size_t count = 0;
  for (auto _ : state) {
    count = 0;
    for (std::size_t i = 0; i < tip_cloud().size(); ++i) count += tip_model().distance(tip_truth, i) <= 0.005;
    benchmark::DoNotOptimize(count);
  }
  per_point(state, tip_cloud().size());
  state.counters["inliers"] = double(count);
}
BENCHMARK(BM_sphere_count_inliers_reference);

void BM_sphere_count_inliers_wrong_hypothesis(benchmark::State& state) {  // stops early against the truth's count
  const std::size_t best = tip_model().count_inliers(tip_truth, 0.005, 0);
  const feeler::Sphere<float> wrong{(kTip + Eigen::Vector3d(0.03, 0.01, 0)).cast<float>(), 0.025f};
  std::size_t count = 0;
  for (auto _ : state) benchmark::DoNotOptimize(count = tip_model().count_inliers(wrong, 0.005, best));
  per_point(state, tip_cloud().size());
  state.counters["count_at_exit"] = double(count);
}
BENCHMARK(BM_sphere_count_inliers_wrong_hypothesis);

void BM_sphere_refit_on_inliers(benchmark::State& state) {
  std::vector<std::uint32_t> inliers;
  tip_model().collect_inliers(tip_truth, 0.005, inliers);
  for (auto _ : state) benchmark::DoNotOptimize(tip_model().refine(tip_truth, inliers));
  state.counters["inliers"] = double(inliers.size());
}
BENCHMARK(BM_sphere_refit_on_inliers)->Unit(benchmark::kMicrosecond);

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
