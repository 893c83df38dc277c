// Parity with PCL on the same clouds: feeler's voxel grid vs pcl::VoxelGrid, crop vs pcl::CropBox,
// radius counts vs KdTreeFLANN::radiusSearch; real Kinect frames (FEELER_SHARED_DIR) and seeded synthetic clouds.
#include <doctest/doctest.h>
#include <feeler/core/random.hpp>

#include <pcl/filters/crop_box.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <feeler/cloud.hpp>

#include "feeler_pcl.hpp"

namespace {

using CloudXyz = pcl::PointCloud<pcl::PointXYZ>;

/// Uniform points in [lo, hi]^3 with a share of NaN points and, optionally, points snapped onto
/// exact multiples of `snap_m` (voxel and box boundaries: where off-by-one differences show).
CloudXyz synthetic(std::uint64_t seed, std::size_t n, float lo, float hi, float snap_m = 0) {
  feeler::SplitMix64 rng{seed};
  CloudXyz cloud;
  cloud.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = cloud[i];
    p.x = rng.uniform(lo, hi);
    p.y = rng.uniform(lo, hi);
    p.z = rng.uniform(lo, hi);
    if (snap_m > 0 && i % 5 == 0) p.x = std::round(p.x / snap_m) * snap_m;
    if (i % 97 == 3) p.z = std::numeric_limits<float>::quiet_NaN();
  }
  cloud.is_dense = false;
  return cloud;
}

std::vector<std::string> kinect_frames() {
  const std::filesystem::path dir = std::filesystem::path(FEELER_SHARED_DIR) / "data" / "rgbd";
  std::vector<std::string> out;
  for (const char* name : {"kinect_milk_cartoon.pcd", "kinect_grabber_frame.pcd"}) {
    if (std::filesystem::exists(dir / name)) out.push_back((dir / name).string());
  }
  if (out.empty()) MESSAGE("no Kinect frames in " << dir.string() << ": real-frame parity skipped");
  return out;
}

template <class P>
pcl::PointCloud<P> load(const std::string& path) {
  pcl::PointCloud<P> cloud;
  REQUIRE_MESSAGE(pcl::io::loadPCDFile(path, cloud) == 0, path);
  return cloud;
}

/// Same voxel set and centroids within 1e-5 m, on exactly the same input points.
template <class P>
void check_voxel_parity(const pcl::PointCloud<P>& cloud, float leaf_m) {
  feeler::VoxelGrid<float> grid({.leaf_size_m = leaf_m});
  const auto ours = grid.downsample(cloud);  // read in place through the adapter

  typename pcl::PointCloud<P>::Ptr input(new pcl::PointCloud<P>(cloud));
  pcl::VoxelGrid<P> theirs_filter;
  theirs_filter.setInputCloud(input);
  theirs_filter.setLeafSize(leaf_m, leaf_m, leaf_m);
  theirs_filter.setSaveLeafLayout(true);  // lets us ask PCL which output point holds voxel (i, j, k)
  pcl::PointCloud<P> theirs;
  theirs_filter.filter(theirs);

  REQUIRE(ours.centroids.size() == theirs.size());
  // PCL's leaf layout maps grid cell (i, j, k) - min_b, flattened with divb_mul, to its output index.
  // (Computed here rather than by getCentroidIndexAt, whose Eigen comma initialiser trips GCC 12's -Warray-bounds.)
  const Eigen::Vector3i min_b = theirs_filter.getMinBoxCoordinates();
  const Eigen::Vector3i mul = theirs_filter.getDivisionMultiplier();
  const std::vector<int>& layout = theirs_filter.getLeafLayout();
  const auto centroid_index_at = [&](const feeler::VoxelKey& k) {
    const long cell =
        long{k.x - min_b.x()} * mul.x() + long{k.y - min_b.y()} * mul.y() + long{k.z - min_b.z()} * mul.z();
    return cell < 0 || cell >= static_cast<long>(layout.size()) ? -1 : layout[static_cast<std::size_t>(cell)];
  };
  std::set<int> matched;
  std::size_t missing = 0;
  double worst_m = 0;
  for (std::size_t v = 0; v < ours.centroids.size(); ++v) {
    const int at = centroid_index_at(grid.keys()[v]);
    if (at < 0) {
      ++missing;  // a voxel of ours that PCL does not have
      continue;
    }
    matched.insert(at);
    const auto& q = theirs[static_cast<std::size_t>(at)];
    worst_m = std::max(worst_m, (ours.centroids[v].template cast<double>() - Eigen::Vector3d(q.x, q.y, q.z)).norm());
  }
  CHECK(missing == 0);
  CHECK(matched.size() == theirs.size());  // one-to-one: the voxel sets are equal
  CHECK(worst_m < 1e-5);
}

void check_crop_parity(const CloudXyz& cloud, const feeler::Box<float>& box) {
  CloudXyz::Ptr input(new CloudXyz(cloud));
  pcl::CropBox<pcl::PointXYZ> crop;
  crop.setInputCloud(input);
  crop.setMin(Eigen::Vector4f(box.min.x(), box.min.y(), box.min.z(), 1));
  crop.setMax(Eigen::Vector4f(box.max.x(), box.max.y(), box.max.z(), 1));
  pcl::Indices theirs;
  crop.filter(theirs);
  const auto ours = feeler::crop_indices(cloud, box);
  REQUIRE(ours.indices.size() == theirs.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < theirs.size(); ++i) differ += ours.indices[i] != static_cast<std::uint32_t>(theirs[i]);
  CHECK(differ == 0);
  CHECK(ours.counts.kept + ours.counts.non_finite + ours.counts.outside == cloud.size());
}

/// Every finite point's count of finite points strictly within radius (itself included).
void check_radius_parity(const CloudXyz& cloud, float radius_m, std::size_t query_stride) {
  const auto ours = feeler::radius_neighbor_counts(cloud, radius_m);
  CloudXyz::Ptr input(new CloudXyz(cloud));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(input);
  pcl::Indices found;
  std::vector<float> d2;
  std::size_t compared = 0, differ = 0;
  for (std::size_t i = 0; i < cloud.size(); i += query_stride) {
    if (!std::isfinite(cloud[i].x) || !std::isfinite(cloud[i].y) || !std::isfinite(cloud[i].z)) {
      differ += ours.counts[i] != 0;
      continue;
    }
    const int n = tree.radiusSearch(cloud[i], radius_m, found, d2);
    if (ours.counts[i] != static_cast<std::uint32_t>(n) && differ++ == 0) {
      MESSAGE("point " << i << ": feeler counts " << ours.counts[i] << ", PCL " << n);
    }
    ++compared;
  }
  CHECK(compared > 100);
  CHECK(differ == 0);
}

}  // namespace

TEST_CASE("voxel grid matches pcl::VoxelGrid on seeded synthetic clouds") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    check_voxel_parity(synthetic(seed, 40000, -0.6f, 0.6f, 0.01f), 0.01f);  // negative coordinates, snapped x
    check_voxel_parity(synthetic(seed + 10, 20000, 0.5f, 2.5f), 0.05f);
    check_voxel_parity(synthetic(seed + 20, 40000, 0.0f, 0.1f), 0.01f);  // dense: about 40 points per voxel
  }
}

TEST_CASE("voxel grid matches pcl::VoxelGrid on real Kinect frames, other point types included") {
  for (const auto& path : kinect_frames()) {
    CAPTURE(path);
    const auto rgba = load<pcl::PointXYZRGBA>(path);  // feeler reads x, y, z at PointXYZRGBA's stride
    check_voxel_parity(rgba, 0.05f);
    // 1 cm on the antenna's reach only: PCL's leaf layout for the whole frame at 1 cm is too big.
    const auto reach =
        feeler::crop_indices(rgba, feeler::Box<float>{.min = {-0.6f, -0.6f, 0}, .max = {0.6f, 0.6f, 1.2f}});
    CloudXyz near;
    for (std::uint32_t i : reach.indices) near.push_back({rgba[i].x, rgba[i].y, rgba[i].z});
    MESSAGE(path << ": " << near.size() << " points within reach");
    CHECK(near.size() > 1000);
    check_voxel_parity(near, 0.01f);
  }
}

TEST_CASE("crop matches pcl::CropBox, boundaries included") {
  const CloudXyz cloud = synthetic(5, 30000, -1, 1, 0.1f);  // many x exactly on the box faces
  check_crop_parity(cloud, {.min = {-0.5f, -0.3f, -0.2f}, .max = {0.5f, 0.4f, 0.7f}});
  check_crop_parity(cloud, {.min = {0.2f, -1, -1}, .max = {0.2f, 1, 1}});  // a flat box: only the snapped plane
  check_crop_parity(cloud, {.min = {2, 2, 2}, .max = {3, 3, 3}});          // nothing inside
  for (const auto& path : kinect_frames()) {
    check_crop_parity(load<pcl::PointXYZ>(path), {.min = {-0.4f, -0.5f, 0.4f}, .max = {0.4f, 0.3f, 1.1f}});
  }
}

TEST_CASE("radius counts match KdTreeFLANN::radiusSearch") {
  check_radius_parity(synthetic(7, 8000, -0.5f, 0.5f), 0.05f, 1);
  check_radius_parity(synthetic(8, 3000, 0, 0.3f), 0.02f, 1);
  for (const auto& path : kinect_frames()) {
    // The 1 cm voxel centroids of the frame, as the density parcel sees them.
    const auto voxels = feeler::voxel_downsample(load<pcl::PointXYZ>(path), 0.01f);
    check_radius_parity(feeler::pcl_adapter::to_pcl(voxels.centroids), 0.03f, 7);
  }
}
