// feeler vs PCL on the calibration's change detection (paper II.B, thesis 4.3): learn the
// background of one frame, return the points of the next in voxels it lacks. PCL: the thesis'
// OctreePointCloudChangeDetector at 1 cm, new voxels with at least 3 points; feeler:
// BackgroundModel at 1 cm, 3 points per voxel, plus its border rule. Both get the same points:
// the 1 m crop of two Kinect-like frames, and the finite points of the full frames.
#include <benchmark/benchmark.h>

#include <pcl/octree/octree_pointcloud_changedetector.h>
#include <pcl/point_types.h>

#include <memory>
#include <vector>

#include <feeler/cloud/background_model.hpp>
#include <feeler/cloud.hpp>

#include "../examples/pcl/feeler_pcl.hpp"
#include "kinect_frame.hpp"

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
  feeler::BackgroundModel<float> model({.max_depth_m = 4.0f});  // nothing cut by depth: as PCL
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

}  // namespace

BENCHMARK_MAIN();
