// feeler vs PCL on the calibration's change detection (paper II.B, thesis 4.3): learn the
// background of one frame, return the points of the next in voxels it lacks. PCL: the thesis'
// OctreePointCloudChangeDetector at 1 cm, new voxels with at least 3 points; feeler:
// BackgroundModel at 1 cm, 3 points per voxel, plus its border rule. Both get the same points:
// the 1 m crop of two Kinect-like frames, and the finite points of the full frames.
// And the tip's sphere RANSAC: PCL's SACSegmentation (SACMODEL_SPHERE, SAC_RANSAC,
// coefficients optimised) against feeler's Ransac + SphereModel reading the same
// pcl::PointCloud<pcl::PointXYZ> in place, with the same threshold, radius limits, confidence and
// iteration cap.
#include <benchmark/benchmark.h>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/octree/octree_pointcloud_changedetector.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include <feeler/cloud.hpp>
#include <feeler/cloud/background_model.hpp>
#include <feeler/geometry/ransac.hpp>
#include <feeler/geometry/sphere_model.hpp>

#include "../examples/pcl/feeler_pcl.hpp"
#include "kinect_frame.hpp"
#include "tip_cloud.hpp"

namespace {

using feeler::Cloud;

struct Pair {
  Cloud<float> background, frame;
  pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_background, pcl_frame;
};

Pair make_pair(Cloud<float> background, Cloud<float> frame) {
  Pair p{std::move(background), std::move(frame), nullptr, nullptr};
  p.pcl_background = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(feeler::pcl_adapter::to_pcl(p.background));
  p.pcl_frame = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(feeler::pcl_adapter::to_pcl(p.frame));
  return p;
}

const Pair& cropped() {
  static const feeler::Sphere<float> reach{.center = {0, 0, 0}, .radius_m = 1.0f};
  static const Pair p = make_pair(feeler::crop(feeler::bench::kinect_frame(1), reach).points,
                                  feeler::crop(feeler::bench::kinect_frame(2), reach).points);
  return p;
}

const Pair& full_frame() {  // PCL's octree takes finite points only
  static const Pair p = make_pair(feeler::finite(feeler::bench::kinect_frame(1)).points,
                                  feeler::finite(feeler::bench::kinect_frame(2)).points);
  return p;
}

void BM_pcl_change_detector(benchmark::State& state, const Pair& pair) {
  std::vector<int> fresh;
  for (auto _ : state) {
    pcl::octree::OctreePointCloudChangeDetector<pcl::PointXYZ> octree(0.01);
    octree.setInputCloud(pair.pcl_background);
    octree.addPointsFromInputCloud();
    octree.switchBuffers();
    octree.setInputCloud(pair.pcl_frame);
    octree.addPointsFromInputCloud();
    fresh.clear();
    octree.getPointIndicesFromNewVoxels(fresh, 3);
    benchmark::DoNotOptimize(fresh.data());
  }
  state.counters["foreground_points"] = static_cast<double>(fresh.size());
}
BENCHMARK_CAPTURE(BM_pcl_change_detector, cropped, cropped())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_pcl_change_detector, full_frame, full_frame())->Unit(benchmark::kMicrosecond);

void BM_feeler_background_model(benchmark::State& state, const Pair& pair) {
  feeler::BackgroundModel<float> model({.max_depth_m = std::nullopt});  // no depth filter: as PCL
  feeler::Foreground<float> fg;
  for (auto _ : state) {
    model.learn(pair.background);
    model.foreground_into(pair.frame, fg);
    benchmark::DoNotOptimize(fg.points.data());
  }
  state.counters["foreground_points"] = static_cast<double>(fg.points.size());
}
BENCHMARK_CAPTURE(BM_feeler_background_model, cropped, cropped())->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_feeler_background_model, full_frame, full_frame())->Unit(benchmark::kMicrosecond);

// ---- sphere RANSAC on the tip -----------------------------------------------------------------

using CloudXyz = pcl::PointCloud<pcl::PointXYZ>;

/// The configuration both sides share: feeler's defaults (5 mm band, radius 5 mm to 0.25 m,
/// at most 1,000 hypotheses) at a given confidence; 1 runs the whole budget.
struct SphereSetup {
  double threshold_m = 0.005, radius_min_m = 0.005, radius_max_m = 0.25, confidence = 0.99;
  int max_iterations = 1000;
};

CloudXyz::Ptr pcl_tip_cloud(std::uint64_t seed) {
  return std::make_shared<CloudXyz>(feeler::pcl_adapter::to_pcl(feeler::bench::tip_cloud(seed)));
}

struct Fit {
  bool found = false;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius_m = 0;
  std::size_t inliers = 0;
};

double centre_error_mm(const Fit& f) { return 1e3 * (f.center - feeler::bench::kTip).norm(); }

/// PCL as a user would call it: SACSegmentation builds its model and RANSAC on every call.
Fit pcl_sphere(const CloudXyz::ConstPtr& cloud, const SphereSetup& s) {
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_SPHERE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(s.threshold_m);
  seg.setRadiusLimits(s.radius_min_m, s.radius_max_m);
  seg.setProbability(s.confidence);
  seg.setMaxIterations(s.max_iterations);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  Fit f;
  if (coefficients.values.size() != 4) return f;
  const auto& v = coefficients.values;
  return {true, Eigen::Vector3d(v[0], v[1], v[2]), double(v[3]), inliers.indices.size()};
}

/// feeler on the very same pcl::PointCloud: the model reads its PointXYZ (16-byte stride) in
/// place through the adapter's CloudTraits, no copy.
Fit feeler_sphere(const CloudXyz& cloud, const SphereSetup& s, std::uint64_t seed) {
  const feeler::Ransac ransac({.inlier_threshold = s.threshold_m,
                               .confidence = s.confidence,
                               .max_iterations = static_cast<std::size_t>(s.max_iterations)});
  const auto r = feeler::find_sphere(
      cloud, {.radius_min_m = float(s.radius_min_m), .radius_max_m = float(s.radius_max_m)}, ransac, seed);
  if (!r.found()) return {};
  return {true, r.model->center.cast<double>(), double(r.model->radius_m), r.inliers.size()};
}

template <class Run>
void sphere_bench(benchmark::State& state, Run run) {
  const CloudXyz::Ptr cloud = pcl_tip_cloud(5);
  std::uint64_t seed = 0;
  double error_sum_mm = 0, worst_mm = 0;
  std::size_t found = 0;
  for (auto _ : state) {
    const Fit f = run(*cloud, ++seed);
    benchmark::DoNotOptimize(f);
    if (f.found) {
      ++found;
      error_sum_mm += centre_error_mm(f);
      worst_mm = std::max(worst_mm, centre_error_mm(f));
    }
  }
  state.counters["found_share"] = double(found) / double(state.iterations());
  state.counters["centre_error_mm"] = found ? error_sum_mm / double(found) : -1;
  state.counters["worst_centre_error_mm"] = found ? worst_mm : -1;
}

void BM_sphere_pcl_sacsegmentation(benchmark::State& state, SphereSetup s) {
  // SACSegmentation takes a shared pointer; an aliasing one to the benchmark's cloud costs nothing.
  sphere_bench(state, [&](const CloudXyz& c, std::uint64_t) {
    return pcl_sphere(CloudXyz::ConstPtr(CloudXyz::ConstPtr(), &c), s);
  });
}
void BM_sphere_feeler_on_pcl_cloud(benchmark::State& state, SphereSetup s) {
  sphere_bench(state, [&](const CloudXyz& c, std::uint64_t seed) { return feeler_sphere(c, s, seed); });
}
BENCHMARK_CAPTURE(BM_sphere_pcl_sacsegmentation, confidence_0_99, SphereSetup{})->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_sphere_feeler_on_pcl_cloud, confidence_0_99, SphereSetup{})->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_sphere_pcl_sacsegmentation, fixed_1000, SphereSetup{.confidence = 1})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_sphere_feeler_on_pcl_cloud, fixed_1000, SphereSetup{.confidence = 1})
    ->Unit(benchmark::kMicrosecond);

/// Accuracy, not time: both over the tip clouds of seeds 1..50 (other noise, other clutter each),
/// feeler's RANSAC seeded with the same number; worst and mean centre error of each.
void BM_sphere_centre_error_50_seeds(benchmark::State& state, SphereSetup s) {
  double worst[2] = {0, 0}, sum[2] = {0, 0};
  std::size_t missed[2] = {0, 0};
  for (auto _ : state) {
    for (std::uint64_t seed = 1; seed <= 50; ++seed) {
      const CloudXyz::Ptr cloud = pcl_tip_cloud(seed);
      const Fit fits[2] = {pcl_sphere(cloud, s), feeler_sphere(*cloud, s, seed)};
      for (int k = 0; k < 2; ++k) {
        if (!fits[k].found) {
          ++missed[k];
          continue;
        }
        worst[k] = std::max(worst[k], centre_error_mm(fits[k]));
        sum[k] += centre_error_mm(fits[k]);
      }
    }
  }
  const double runs = 50.0 * double(state.iterations());
  state.counters["pcl_worst_mm"] = worst[0];
  state.counters["pcl_mean_mm"] = sum[0] / (runs - double(missed[0]));
  state.counters["pcl_missed"] = double(missed[0]);
  state.counters["feeler_worst_mm"] = worst[1];
  state.counters["feeler_mean_mm"] = sum[1] / (runs - double(missed[1]));
  state.counters["feeler_missed"] = double(missed[1]);
}
BENCHMARK_CAPTURE(BM_sphere_centre_error_50_seeds, confidence_0_99, SphereSetup{})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_sphere_centre_error_50_seeds, fixed_1000, SphereSetup{.confidence = 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
