// The PCL adapter: which point types model feeler's concepts (compile time), and that feeler reads
// a pcl::PointCloud in place, with the same answers as from a copy into feeler's own cloud.
#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <limits>

#include <feeler/cloud.hpp>

#include "feeler_pcl.hpp"

namespace {

struct XyzWithGap {  // a user point type whose y does not follow x: a PointCloud, never contiguous
  float x, pad, y, z;
};
struct DoubleXyz {
  double x, y, z;
};
struct OnlyXy {
  float x, y;
};
struct MixedXyz {
  float x, y;
  double z;
};

}  // namespace

template <class P>
constexpr bool adapted = feeler::PointCloud<pcl::PointCloud<P>>;
template <class P>
constexpr bool contiguous = feeler::ContiguousCloud<pcl::PointCloud<P>>;

static_assert(contiguous<pcl::PointXYZ> && contiguous<pcl::PointXYZI> && contiguous<pcl::PointXYZRGB> &&
              contiguous<pcl::PointXYZRGBA> && contiguous<pcl::PointNormal> && contiguous<pcl::PointXYZRGBNormal> &&
              contiguous<pcl::PointXYZL> && contiguous<pcl::PointWithViewpoint>);
static_assert(adapted<XyzWithGap> && !contiguous<XyzWithGap>);
static_assert(contiguous<DoubleXyz> && std::same_as<feeler::scalar_t<pcl::PointCloud<DoubleXyz>>, double>);
static_assert(!adapted<pcl::Normal> && !adapted<pcl::PointUV> && !adapted<OnlyXy> && !adapted<MixedXyz>);

TEST_CASE_TEMPLATE("a pcl::PointCloud is read in place, at PCL's stride", P, pcl::PointXYZ, pcl::PointXYZI,
                   pcl::PointXYZRGB, pcl::PointNormal) {
  pcl::PointCloud<P> cloud;
  cloud.resize(50);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cloud[i].x = 0.01f * static_cast<float>(i);
    cloud[i].y = -0.02f * static_cast<float>(i);
    cloud[i].z = 1.0f + 0.001f * static_cast<float>(i * i);
  }
  cloud[7].y = std::numeric_limits<float>::quiet_NaN();
  using Traits = feeler::CloudTraits<pcl::PointCloud<P>>;
  CHECK(Traits::data(cloud) == &cloud[0].x);  // no copy: feeler reads PCL's own memory
  CHECK(Traits::stride_bytes(cloud) == sizeof(P));
  CHECK(feeler::size(cloud) == 50);

  feeler::Cloud<float> copy;
  for (const auto& p : cloud) copy.push_back({p.x, p.y, p.z});
  for (std::size_t i : {0u, 7u, 49u}) {
    CHECK(feeler::point(cloud, i).x() == copy[i].x());
    CHECK(feeler::point(cloud, i).z() == copy[i].z());
  }
  const feeler::Box<float> box{.min = {0.1f, -1, 0}, .max = {0.4f, 0, 2}};
  const auto from_pcl = feeler::crop_indices(cloud, box);
  const auto from_copy = feeler::crop_indices(copy, box);
  CHECK(from_pcl.indices == from_copy.indices);
  CHECK(from_pcl.counts.non_finite == 1);
  const auto voxels = feeler::voxel_downsample(cloud, 0.05f);
  CHECK(voxels.centroids == feeler::voxel_downsample(copy, 0.05f).centroids);
}

TEST_CASE("a point type with a gap between x and y goes through point(), with the same result") {
  pcl::PointCloud<XyzWithGap> cloud;
  feeler::Cloud<float> copy;
  for (int i = 0; i < 20; ++i) {
    const float v = 0.1f * static_cast<float>(i);
    cloud.push_back({v, 99.0f, -v, 2 * v});
    copy.push_back({v, -v, 2 * v});
  }
  CHECK(feeler::voxel_downsample(cloud, 0.25f).centroids == feeler::voxel_downsample(copy, 0.25f).centroids);
}

TEST_CASE("to_pcl copies back and tracks is_dense") {
  feeler::Cloud<float> points = {{1, 2, 3}, {4, 5, 6}};
  auto pcl_cloud = feeler::pcl_adapter::to_pcl(points);
  REQUIRE(pcl_cloud.size() == 2);
  CHECK(pcl_cloud[1].y == 5.0f);
  CHECK(pcl_cloud.is_dense);
  points[0].x() = std::numeric_limits<float>::infinity();
  CHECK_FALSE(feeler::pcl_adapter::to_pcl<pcl::PointXYZI>(points).is_dense);
}
