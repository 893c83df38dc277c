// feeler vs PCL on the front end of every frame (paper II.C): drop invalid points, crop to the
// antenna's reach, 1 cm voxels. PCL: removeNaNFromPointCloud + CropBox + VoxelGrid; feeler: one
// fused pass, on the same pcl::PointCloud read in place and on its own Cloud<float>.
// Frames (argument): 0 = synthetic kinect_frame(1), 1 = real kinect_milk_cartoon, 2 = real kinect_grabber_frame.
#include <benchmark/benchmark.h>

#include <pcl/filters/crop_box.h>
#include <pcl/filters/filter.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <feeler/cloud.hpp>

#include "../examples/pcl/feeler_pcl.hpp"
#include "kinect_frame.hpp"

namespace {

using CloudXyz = pcl::PointCloud<pcl::PointXYZ>;

/// The real frames: $FEELER_SHARED_DIR/data/rgbd, else ../shared next to the repository.
std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("FEELER_SHARED_DIR")) return env;
  return std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "shared";
}

/// Frame `index` as PCL sees it (organised, NaN for invalid pixels); empty when the file is absent.
const CloudXyz& pcl_frame(int index) {
  static std::array<CloudXyz, 3> frames;
  static std::array<bool, 3> loaded{};
  CloudXyz& f = frames[static_cast<std::size_t>(index)];
  if (!loaded[static_cast<std::size_t>(index)]) {
    loaded[static_cast<std::size_t>(index)] = true;
    if (index == 0) {
      f = feeler::pcl_adapter::to_pcl(feeler::bench::kinect_frame(1));
      f.width = 640;
      f.height = 480;
    } else {
      const char* name = index == 1 ? "kinect_milk_cartoon.pcd" : "kinect_grabber_frame.pcd";
      if (pcl::io::loadPCDFile(shared_dir() / "data" / "rgbd" / name, f) != 0) f.clear();
    }
  }
  return f;
}

// The region both sides keep: the box around the 1 m reach ahead of the antenna (CropBox is a box).
const feeler::Box<float> reach_box{.min = {-1, -1, 0}, .max = {1, 1, 1}};
constexpr float leaf_m = 0.01f;  // paper II.C

void per_point(benchmark::State& state, std::size_t points, std::size_t voxels) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points));
  state.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(points) * state.iterations(),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["points"] = static_cast<double>(points);
  state.counters["voxels"] = static_cast<double>(voxels);
}

bool have_frame(benchmark::State& state, const CloudXyz& frame) {
  if (!frame.empty()) return true;
  state.SkipWithError("frame not found (set FEELER_SHARED_DIR)");
  return false;
}

void BM_pcl_nan_crop_voxel(benchmark::State& state) {
  const CloudXyz& frame = pcl_frame(static_cast<int>(state.range(0)));
  if (!have_frame(state, frame)) return;
  CloudXyz::Ptr input(new CloudXyz(frame)), finite(new CloudXyz), cropped(new CloudXyz);
  CloudXyz voxels;
  pcl::Indices kept;
  pcl::CropBox<pcl::PointXYZ> crop;
  crop.setMin(Eigen::Vector4f(reach_box.min.x(), reach_box.min.y(), reach_box.min.z(), 1));
  crop.setMax(Eigen::Vector4f(reach_box.max.x(), reach_box.max.y(), reach_box.max.z(), 1));
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setLeafSize(leaf_m, leaf_m, leaf_m);
  for (auto _ : state) {
    pcl::removeNaNFromPointCloud(*input, *finite, kept);
    crop.setInputCloud(finite);
    crop.filter(*cropped);
    grid.setInputCloud(cropped);
    grid.filter(voxels);
    benchmark::DoNotOptimize(voxels.points.data());
  }
  per_point(state, frame.size(), voxels.size());
}
BENCHMARK(BM_pcl_nan_crop_voxel)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_feeler_crop_voxel_on_pcl_cloud(benchmark::State& state) {
  const CloudXyz& frame = pcl_frame(static_cast<int>(state.range(0)));
  if (!have_frame(state, frame)) return;
  feeler::VoxelGrid<float> grid({.leaf_size_m = leaf_m});
  feeler::VoxelResult<float> out;
  for (auto _ : state) {
    grid.downsample_into(frame, reach_box, out);  // the pcl::PointCloud itself, no copy
    benchmark::DoNotOptimize(out.centroids.data());
  }
  per_point(state, frame.size(), out.centroids.size());
}
BENCHMARK(BM_feeler_crop_voxel_on_pcl_cloud)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_feeler_crop_voxel_on_cloud(benchmark::State& state) {
  const CloudXyz& frame = pcl_frame(static_cast<int>(state.range(0)));
  if (!have_frame(state, frame)) return;
  feeler::Cloud<float> cloud;
  for (const auto& p : frame) cloud.push_back({p.x, p.y, p.z});
  feeler::VoxelGrid<float> grid({.leaf_size_m = leaf_m});
  feeler::VoxelResult<float> out;
  for (auto _ : state) {
    grid.downsample_into(cloud, reach_box, out);
    benchmark::DoNotOptimize(out.centroids.data());
  }
  per_point(state, frame.size(), out.centroids.size());
}
BENCHMARK(BM_feeler_crop_voxel_on_cloud)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
