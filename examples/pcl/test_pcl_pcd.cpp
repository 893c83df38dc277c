// feeler's own PCD reader (io/pcd.hpp) against pcl::io::loadPCDFile on the real Kinect frames
// (binary_compressed) and on files PCL writes in ascii, binary and binary_compressed.
#include <doctest/doctest.h>
#include <unistd.h>

#include <pcl/io/pcd_io.h>

#include <cstring>
#include <filesystem>
#include <string>

#include <feeler/core/random.hpp>
#include <feeler/io/pcd.hpp>

namespace {
void check_same(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> pcl_cloud;
  REQUIRE(pcl::io::loadPCDFile(path, pcl_cloud) == 0);
  const feeler::io::PcdData ours = feeler::io::read_pcd(path);
  CHECK(ours.width == pcl_cloud.width);
  CHECK(ours.height == pcl_cloud.height);
  REQUIRE(ours.points.size() == pcl_cloud.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < ours.points.size(); ++i)
    differ += std::memcmp(ours.points[i].data(), &pcl_cloud[i].x, 3 * sizeof(float)) != 0;  // NaNs bit for bit
  CHECK(differ == 0);
}
}  // namespace

TEST_CASE("the real Kinect frames read exactly as PCL reads them") {
  for (const char* name : {"kinect_milk_cartoon.pcd", "kinect_grabber_frame.pcd"}) {
    const std::string path = std::string(FEELER_SHARED_DIR) + "/data/rgbd/" + name;
    if (!std::filesystem::exists(path)) {
      MESSAGE("skipped: " << path << " not found");
      continue;
    }
    CAPTURE(name);
    check_same(path);
  }
}

TEST_CASE("files PCL writes in ascii, binary and binary_compressed read as PCL reads them") {
  pcl::PointCloud<pcl::PointXYZRGBA> cloud(40, 30);  // organised, with an extra field and NaN pixels
  feeler::SplitMix64 g(9);
  for (auto& p : cloud) {
    p.x = static_cast<float>(g.uniform(-2, 2));
    p.y = static_cast<float>(g.uniform(-1, 1));
    p.z = static_cast<float>(g.uniform(0.5, 4));
    p.rgba = static_cast<std::uint32_t>(g.next());
    if (g.chance(0.2)) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  }
  const std::string base =
      (std::filesystem::temp_directory_path() / ("feeler_pcd_" + std::to_string(::getpid()))).string();
  for (int mode = 0; mode < 3; ++mode) {
    const std::string path = base + std::to_string(mode) + ".pcd";
    pcl::PCDWriter writer;
    if (mode == 0) writer.writeASCII(path, cloud, 9);
    if (mode == 1) writer.writeBinary(path, cloud);
    if (mode == 2) writer.writeBinaryCompressed(path, cloud);
    CAPTURE(mode);
    check_same(path);
    std::filesystem::remove(path);
  }
}
