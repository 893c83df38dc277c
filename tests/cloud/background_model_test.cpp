// Background model: foreground against a brute-force reference, the noise rules, the depth limit,
// and a rendered scene where only the new ball comes out.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <vector>

#include "feeler/cloud/background_model.hpp"
#include "feeler/cloud/strided_view.hpp"
#include "support/draws.hpp"
#include "support/synthetic_scene.hpp"

using feeler::BackgroundModel;
using feeler::Cloud;
using feeler::Point3;
using feeler::test::Rng;

namespace {

using Key = std::tuple<long, long, long>;
Key key_of(const Point3<float>& p, double leaf) {
  return {long(std::floor(double(p.x()) / leaf)), long(std::floor(double(p.y()) / leaf)),
          long(std::floor(double(p.z()) / leaf))};
}

/// The rule written out the slow way, with std::set and std::map: the indices of the foreground points.
/// No max_depth: every finite point is usable.
std::vector<std::uint32_t> reference_indices(const Cloud<float>& bg, const Cloud<float>& frame, double leaf,
                                             std::optional<double> max_depth, unsigned min_points, bool border) {
  auto usable = [&](const Point3<float>& p) {
    return p.allFinite() && (!max_depth || (p.z() > 0 && p.z() <= float(*max_depth)));
  };
  std::set<Key> background;
  for (const auto& p : bg)
    if (usable(p)) background.insert(key_of(p, leaf));
  std::map<Key, unsigned> count;
  for (const auto& p : frame)
    if (usable(p) && !background.count(key_of(p, leaf))) ++count[key_of(p, leaf)];
  auto touches = [&](const Key& k) {
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz)
          if (background.count({std::get<0>(k) + dx, std::get<1>(k) + dy, std::get<2>(k) + dz})) return true;
    return false;
  };
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < frame.size(); ++i) {
    const Point3<float>& p = frame[i];
    if (!usable(p)) continue;
    const Key k = key_of(p, leaf);
    if (background.count(k) || count[k] < min_points || (border && touches(k))) continue;
    out.push_back(i);
  }
  return out;
}

Cloud<float> reference_foreground(const Cloud<float>& bg, const Cloud<float>& frame, double leaf, double max_depth,
                                  unsigned min_points, bool border) {
  Cloud<float> out;
  for (std::uint32_t i : reference_indices(bg, frame, leaf, max_depth, min_points, border)) out.push_back(frame[i]);
  return out;
}

Cloud<float> clustered(Rng& rng, std::size_t clusters, std::size_t per_cluster) {
  Cloud<float> out;
  for (std::size_t c = 0; c < clusters; ++c) {
    const Eigen::Vector3d centre = feeler::test::uniform3(rng, {-0.3, -0.3, 0.2}, {0.3, 0.3, 1.7});
    const std::size_t n = 1 + rng.next() % per_cluster;
    for (std::size_t i = 0; i < n; ++i) out.push_back((centre + 0.015 * feeler::test::normal3(rng)).cast<float>());
  }
  out.push_back(Point3<float>::Constant(std::nanf("")));
  out.push_back(Point3<float>(0, 0, -1));
  return out;
}

}  // namespace

TEST_CASE("foreground matches a brute-force reference") {
  Rng rng{9};
  for (int trial = 0; trial < 20; ++trial) {
    const Cloud<float> bg = clustered(rng, 60, 40), frame = clustered(rng, 60, 40);
    for (bool border : {false, true})
      for (unsigned min_points : {1u, 3u, 8u}) {
        BackgroundModel<float> model({.leaf_size_m = 0.01f,
                                      .max_depth_m = 1.5f,
                                      .min_points_per_voxel = min_points,
                                      .reject_border_voxels = border});
        model.learn(bg);
        const auto fg = model.foreground(frame);
        const Cloud<float> expected = reference_foreground(bg, frame, 0.01, 1.5, min_points, border);
        REQUIRE(fg.points.size() == expected.size());
        CHECK(fg.points == expected);
        const auto& c = fg.counts;
        CHECK(c.input == frame.size());
        CHECK(c.input == c.non_finite + c.beyond_depth + c.out_of_range + c.background + c.border + c.sparse + c.kept);
        CHECK(c.non_finite == 1);
        if (!border) CHECK(c.border == 0);
      }
  }
}

TEST_CASE("foreground indices point into the input; without a depth limit every finite point takes part") {
  Rng rng{10};
  for (int trial = 0; trial < 10; ++trial) {
    Cloud<float> bg = clustered(rng, 60, 40), frame = clustered(rng, 60, 40);
    // Points the 1.5 m limit cuts: behind the camera and far away, in new voxels of several points.
    for (int i = 0; i < 4; ++i) {
      frame.push_back(Point3<float>(0.105f, 0.105f, -0.5f - 0.001f * float(i)));
      frame.push_back(Point3<float>(0.105f, 0.105f, 7.0f + 0.001f * float(i)));
    }
    for (std::optional<float> limit : {std::optional<float>(1.5f), std::optional<float>()}) {
      BackgroundModel<float> model({.max_depth_m = limit});
      model.learn(bg);
      const auto fg = model.foreground(frame);
      const auto want =
          reference_indices(bg, frame, 0.01, limit ? std::optional<double>(*limit) : std::nullopt, 3, true);
      CHECK(fg.indices == want);
      REQUIRE(fg.indices.size() == fg.points.size());
      for (std::size_t i = 0; i < fg.indices.size(); ++i) CHECK(fg.points[i] == frame[fg.indices[i]]);
      const auto& c = fg.counts;
      CHECK(c.input == c.non_finite + c.beyond_depth + c.out_of_range + c.background + c.border + c.sparse + c.kept);
      if (!limit) {
        CHECK(c.beyond_depth == 0);
        CHECK(c.kept >= 8);  // the two clusters of four behind and beyond
      }
    }
  }
}

TEST_CASE("background noise rules on hand-placed voxels") {
  // Background: one point in voxel (10, 10, 50) of 1 cm.
  const Cloud<float> bg = {Point3<float>(0.105f, 0.105f, 0.505f)};
  Cloud<float> frame;
  for (int i = 0; i < 5; ++i) frame.push_back(Point3<float>(0.115f, 0.105f, 0.5051f + 0.0001f * i));  // neighbour
  for (int i = 0; i < 5; ++i) frame.push_back(Point3<float>(0.305f, 0.105f, 0.5051f + 0.0001f * i));  // far, dense
  frame.push_back(Point3<float>(0.405f, 0.105f, 0.505f));                                             // far, alone
  frame.push_back(Point3<float>(0.105f, 0.105f, 0.509f));                                             // background
  frame.push_back(Point3<float>(0.0f, 0.0f, 2.0f));                                                   // too deep

  BackgroundModel<float> with_border;
  with_border.learn(bg);
  auto fg = with_border.foreground(frame);
  CHECK(fg.counts.border == 5);
  CHECK(fg.counts.sparse == 1);
  CHECK(fg.counts.background == 1);
  CHECK(fg.counts.beyond_depth == 1);
  CHECK(fg.counts.kept == 5);
  CHECK(fg.voxels == 1);
  CHECK(fg.voxels_cut == 2);

  BackgroundModel<float> without_border({.reject_border_voxels = false});
  without_border.learn(bg);
  fg = without_border.foreground(frame);
  CHECK(fg.counts.border == 0);
  CHECK(fg.counts.kept == 10);

  // learn() replaces, add() accumulates.
  without_border.add(Cloud<float>{Point3<float>(0.305f, 0.105f, 0.505f)});
  CHECK(without_border.foreground(frame).counts.kept == 5);
  without_border.learn(Cloud<float>{});
  CHECK(without_border.empty());
  CHECK(without_border.foreground(frame).counts.kept == 10);  // the alone one is still sparse
}

TEST_CASE("on a rendered scene only the new ball is foreground") {
  using namespace feeler::test;
  StaticScene scene;
  scene.planes.push_back({Eigen::Vector3d(0, 1, 0), 0.30});  // ground on a voxel face: the worst case
  scene.planes.push_back({Eigen::Vector3d(0, 0, 1), 1.20});  // wall
  scene.boxes.push_back({{-0.4, 0.1, 0.8}, {-0.2, 0.3, 1.0}});
  Camera cam{.width = 320, .height = 240, .fx = 262.5, .fy = 262.5, .cx = 159.5, .cy = 119.5};
  Rng rng{1};
  BackgroundModel<float> model;
  for (int f = 0; f < 3; ++f) model.add(render(scene, cam, rng));

  const Eigen::Vector3d centre(0.1, 0.0, 0.8);
  StaticScene with_ball = scene;
  with_ball.balls.push_back({centre, 0.03});
  for (int f = 0; f < 5; ++f) {
    const auto fg = model.foreground(render(with_ball, cam, rng));
    std::size_t near_ball = 0;
    for (const auto& p : fg.points) near_ball += (p.cast<double>() - centre).norm() < 0.04;
    CHECK(fg.points.size() > 150);         // the visible cap: about 290 pixels
    CHECK(near_ball == fg.points.size());  // nothing from the noisy ground, wall or box
  }
  // Without the border rule the noisy ground leaks through.
  BackgroundModel<float> no_border({.reject_border_voxels = false});
  no_border.learn(render(scene, cam, rng));
  std::size_t leaked = 0;
  for (const auto& p : no_border.foreground(render(with_ball, cam, rng)).points)
    leaked += (p.cast<double>() - centre).norm() >= 0.04;
  CHECK(leaked > 0);
}

TEST_CASE("background settings are validated") {
  CHECK_THROWS_AS(BackgroundModel<float>({.leaf_size_m = 0}), feeler::InvalidArgument);
  CHECK_THROWS_AS(BackgroundModel<float>({.max_depth_m = -1}), feeler::InvalidArgument);
  CHECK_THROWS_AS(BackgroundModel<float>({.max_depth_m = std::numeric_limits<float>::infinity()}),
                  feeler::InvalidArgument);  // "no limit" is nullopt, not a magic number
  CHECK_NOTHROW(BackgroundModel<float>({.max_depth_m = std::nullopt}));
  CHECK_THROWS_AS(BackgroundModel<float>({.min_points_per_voxel = 0}), feeler::InvalidArgument);
  CHECK_THROWS_AS(BackgroundModel<float>({.min_points_per_voxel = 253}),
                  feeler::InvalidArgument);  // counters are 8-bit
  CHECK_NOTHROW(BackgroundModel<float>({.min_points_per_voxel = 252}));
}

TEST_CASE("every cloud layout and scalar gives the same foreground: block and scalar paths agree") {
  Rng rng{21};
  for (int trial = 0; trial < 10; ++trial) {
    const Cloud<float> bg = clustered(rng, 60, 40), frame = clustered(rng, 60, 41);
    BackgroundModel<float> model;
    model.learn(bg);
    const auto want = model.foreground(frame);
    CHECK(want.points == reference_foreground(bg, frame, 0.01, 1.5, 3, true));

    // Interleaved like PCL's PointXYZ (16 bytes), through the four-lane strided loads.
    std::vector<float> padded;
    for (const auto& p : frame) padded.insert(padded.end(), {p.x(), p.y(), p.z(), -7.0f});
    const feeler::StridedView<float> view(padded.data(), frame.size(), 4 * sizeof(float));
    CHECK(model.foreground(view).points == want.points);

    // Row-major storage is not contiguous per point: the scalar loop.
    Eigen::Matrix<float, 3, Eigen::Dynamic, Eigen::RowMajor> rows(3, static_cast<Eigen::Index>(frame.size()));
    for (std::size_t i = 0; i < frame.size(); ++i) rows.col(static_cast<Eigen::Index>(i)) = frame[i];
    const auto by_rows = model.foreground(rows);
    CHECK(by_rows.points == want.points);
    CHECK(by_rows.voxels == want.voxels);
    CHECK(by_rows.voxels_cut == want.voxels_cut);

    // Double: the scalar loop again, on the same values.
    Cloud<double> bg_d, frame_d;
    for (const auto& p : bg) bg_d.push_back(p.cast<double>());
    for (const auto& p : frame) frame_d.push_back(p.cast<double>());
    BackgroundModel<double> model_d;
    model_d.learn(bg_d);
    const auto got_d = model_d.foreground(frame_d);
    REQUIRE(got_d.points.size() == want.points.size());
    std::size_t differ = 0;  // 1/leaf rounds differently in double: a boundary point may move
    for (std::size_t i = 0; i < want.points.size(); ++i) differ += !(got_d.points[i].cast<float>() == want.points[i]);
    CHECK(differ == 0);
    CHECK(got_d.counts.kept == want.counts.kept);
    CHECK(got_d.counts.background == want.counts.background);
  }
}

TEST_CASE("foreground voxel counts: kept and cut voxels match a count of distinct new voxels") {
  Rng rng{33};
  for (int trial = 0; trial < 10; ++trial) {
    const Cloud<float> bg = clustered(rng, 50, 40), frame = clustered(rng, 50, 40);
    BackgroundModel<float> model;
    model.learn(bg);
    const auto fg = model.foreground(frame);
    std::set<Key> background, fresh, kept;
    auto usable = [](const Point3<float>& p) { return p.allFinite() && p.z() > 0 && p.z() <= 1.5f; };
    for (const auto& p : bg)
      if (usable(p)) background.insert(key_of(p, 0.01));
    for (const auto& p : frame)
      if (usable(p) && !background.count(key_of(p, 0.01))) fresh.insert(key_of(p, 0.01));
    for (const auto& p : fg.points) kept.insert(key_of(p, 0.01));
    CHECK(fg.voxels == kept.size());
    CHECK(fg.voxels + fg.voxels_cut == fresh.size());
  }
}
