// Real sensor data: a 640x480 Kinect frame (../shared/data/rgbd, PCL binary_compressed, ~21% NaN),
// cropped and voxelised through a PCL-like strided view, checked against the brute-force references.
#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include "feeler/cloud.hpp"
#include "support/cloud_fixtures.hpp"
#include "support/pcd.hpp"

namespace {

using feeler::test::Ref;
using P3f = Eigen::Vector3f;

const std::string kFrame = std::string(FEELER_SHARED_DIR) + "/data/rgbd/kinect_milk_cartoon.pcd";

}  // namespace

TEST_CASE("Kinect frame: finite, sphere crop and 1 cm voxels match the references on real data") {
  if (!std::filesystem::exists(kFrame)) {
    MESSAGE("skipped: " << kFrame << " not found");
    return;
  }
  const feeler::test::PcdCloud frame = feeler::test::read_pcd(kFrame);
  REQUIRE(frame.width == 640);
  REQUIRE(frame.height == 480);
  REQUIRE(frame.points.size() == 640u * 480u);
  Ref<float> ref;
  for (const auto& p : frame.points) ref.push_back(P3f(p.x, p.y, p.z));
  // Zero-copy view of the PCL-like records (16 bytes: x y z rgba).
  const feeler::StridedView<float> view(&frame.points.front().x, frame.points.size(), sizeof(feeler::test::PcdPoint));

  std::size_t nan = 0;
  for (const auto& p : ref) nan += !feeler::test::finite3(p);
  MESSAGE("kinect frame: " << nan << " non-finite of " << ref.size());
  CHECK(nan > ref.size() / 10);  // the README says about 21%: a decoding error would not give that
  CHECK(nan < ref.size() / 3);

  const auto finite = feeler::finite(view);
  CHECK(finite.counts.non_finite == nan);
  CHECK(finite.points.size() == ref.size() - nan);

  // The camera sees the table about 1 m away: a 1 m sphere around a point 1 m ahead cuts a real part.
  const feeler::Sphere<float> sphere{.center = P3f(0, 0, 1), .radius_m = 1};
  const auto inside = [&](const P3f& p) { return feeler::test::dist2(p, sphere.center) <= 1.0f; };
  const auto cropped = feeler::crop(view, sphere);
  std::size_t want_kept = 0;
  for (const auto& p : ref) want_kept += feeler::test::finite3(p) && inside(p);
  CHECK(cropped.counts.kept == want_kept);
  CHECK(cropped.counts.non_finite == nan);
  CHECK(cropped.counts.outside == ref.size() - nan - want_kept);
  CHECK(want_kept > 1000);

  feeler::VoxelGrid<float> grid({.leaf_size_m = 0.01f});
  for (bool fused : {true, false}) {
    CAPTURE(fused);
    const auto out = fused ? grid.downsample(view, sphere) : grid.downsample(cropped.points);
    const auto want = fused ? feeler::test::ref_voxels<float>(ref, 0.01f, inside)
                            : feeler::test::ref_voxels<float>(cropped.points, 0.01f, [](const P3f&) { return true; });
    REQUIRE(out.centroids.size() == want.voxels.size());
    std::size_t bad = 0;
    for (std::size_t v = 0; v < want.voxels.size(); ++v) {
      const auto& w = want.voxels[v];
      bad += !(grid.keys()[v].x == w.x && grid.keys()[v].y == w.y && grid.keys()[v].z == w.z &&
               out.points_per_voxel[v] == w.n && feeler::test::close(out.centroids[v], w.centroid));
    }
    CHECK(bad == 0);
    CHECK(out.counts.kept == want_kept);
    MESSAGE("kinect frame: " << want_kept << " points in the 1 m sphere -> " << out.centroids.size() << " voxels");
  }
}
