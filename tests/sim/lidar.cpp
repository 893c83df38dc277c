// The simulated spinning LiDAR and the degraded views, against geometry computed by hand.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <set>
#include <utility>

#include "feeler/sim/lidar.hpp"
#include "feeler/sim/scene.hpp"
#include "feeler/sim/views.hpp"
#include "support/sim_fixtures.hpp"

using namespace feeler::sim;
using feeler::test::kDeg;

namespace {

// A wall 20 m wide and 30 m tall whose face is the plane z = distance of the sensor frame.
World wall_at(double distance_m, double sensor_height_m) {
  World w;
  w.add(Body{Box{Eigen::Vector3d(0, -sensor_height_m, distance_m + 0.5), Eigen::Matrix3d::Identity(), {10, 15, 0.5}},
             Material::Rigid});
  return w;
}
}  // namespace

TEST_CASE("a LiDAR ring hits a wall at the height its elevation angle gives: y = -range x tan(elevation)") {
  for (const LidarSettings& preset : {LidarSettings::vlp16(), LidarSettings::hdl64e(), LidarSettings::os1_64()}) {
    CAPTURE(preset.model);
    LidarSettings s = preset;
    s.range_noise_m = 0;
    s.dropout = 0;
    s.azimuth_min_deg = -10;
    s.azimuth_max_deg = 10;
    const double distance = 8.0;
    const LidarScan scan = SpinningLidar(s).scan(wall_at(distance, 0), Eigen::Isometry3d::Identity(), 1);
    const auto steps = static_cast<std::size_t>(std::floor(20.0 / s.azimuth_step_deg));
    REQUIRE(scan.points.size() == steps * s.elevations_deg.size());  // every ray hits the wall
    std::set<int> rings;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const auto& p = scan.points[i];
      const double e = s.elevations_deg[scan.ring[i]] * kDeg;
      const double azimuth = std::atan2(p.x(), p.z());
      REQUIRE(p.z() == doctest::Approx(distance).epsilon(1e-6));
      // On the plane z = d: x = d tan(azimuth), and the ray's vertical angle is its elevation.
      REQUIRE(p.y() == doctest::Approx(-distance * std::tan(e) / std::cos(azimuth)).epsilon(1e-5));
      REQUIRE(std::abs(azimuth) <= 10 * kDeg + 1e-9);
      rings.insert(scan.ring[i]);
    }
    CHECK(rings.size() == s.elevations_deg.size());
  }
}

TEST_CASE("LiDAR presets: ring counts and elevation ranges of the data sheets") {
  const LidarSettings v = LidarSettings::vlp16(), h = LidarSettings::hdl64e(), o = LidarSettings::os1_64();
  CHECK(v.elevations_deg.size() == 16);
  CHECK(v.elevations_deg.front() == doctest::Approx(-15));
  CHECK(v.elevations_deg.back() == doctest::Approx(15));
  CHECK(v.elevations_deg[1] - v.elevations_deg[0] == doctest::Approx(2));
  CHECK(h.elevations_deg.size() == 64);
  CHECK(h.elevations_deg.front() == doctest::Approx(2.0));
  CHECK(h.elevations_deg.back() == doctest::Approx(-24.33));
  CHECK(o.elevations_deg.size() == 64);
  CHECK(o.elevations_deg.front() - o.elevations_deg.back() == doctest::Approx(33.2));
  LidarSettings bad = v;
  bad.elevations_deg.push_back(95);
  CHECK_THROWS_AS(SpinningLidar{bad}, feeler::InvalidArgument);
  bad = v;
  bad.dropout = 1;
  CHECK_THROWS_AS(SpinningLidar{bad}, feeler::InvalidArgument);
}

TEST_CASE("LiDAR range noise and dropout follow their settings; the same seed gives the same scan") {
  LidarSettings s = LidarSettings::vlp16();
  s.azimuth_min_deg = -20;
  s.azimuth_max_deg = 20;
  s.range_noise_m = 0.03;
  s.dropout = 0.2;
  const World wall = wall_at(5.0, 0);
  const LidarScan a = SpinningLidar(s).scan(wall, Eigen::Isometry3d::Identity(), 7);
  const LidarScan b = SpinningLidar(s).scan(wall, Eigen::Isometry3d::Identity(), 7);
  CHECK(a.points == b.points);
  const double rays = std::floor(40.0 / s.azimuth_step_deg) * 16;
  const double kept = static_cast<double>(a.points.size()) / rays;
  CHECK(kept == doctest::Approx(0.8).epsilon(0.05));  // 3200 rays: 0.8 +- 0.007 (1 sigma)
  // The range error along each ray: the point's distance against the wall's along that direction.
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const Eigen::Vector3d p = a.points[i].cast<double>();
    const double err = p.norm() - 5.0 * p.norm() / p.z();
    sum += err, sum2 += err * err;
  }
  const double n = static_cast<double>(a.points.size());
  CHECK(std::abs(sum / n) < 0.003);
  CHECK(std::sqrt(sum2 / n) == doctest::Approx(0.03).epsilon(0.08));
}

TEST_CASE("a LiDAR view: the object's returns only, in the levelled ground frame, enough of them") {
  for (ObjectKind kind : {ObjectKind::Wall, ObjectKind::CarBody, ObjectKind::Pole, ObjectKind::Hedge}) {
    CAPTURE(std::string(to_string(kind)));
    const LidarView v = lidar_view(kind, 3, 0, LidarSettings::vlp16());
    CHECK(v.segment.size() >= 20);
    CHECK(v.ground_returns > 0);
    CHECK(v.range_m >= 2.0);
    CHECK(v.range_m <= 25.0);
    const Aabb box = v.object.bounds();
    for (const auto& p : v.segment) {
      // The sensor is 1.7 m up: ground-frame heights lie within the object's, which stands on y = 0.
      REQUIRE(-p.y() >= -0.05);
      REQUIRE(-p.y() <= -box.min.y() + 0.1);
    }
    const LidarView again = lidar_view(kind, 3, 0, LidarSettings::vlp16());
    CHECK(again.segment == v.segment);
    CHECK(lidar_view(kind, 3, 1, LidarSettings::vlp16()).segment != v.segment);  // another approach
  }
}

TEST_CASE("degraded Kinect views: subsampled, noisier, half occluded") {
  const Scene scene = make_scene_view(ObjectKind::Rock, 2, 1);
  const DepthCamera camera;
  const feeler::Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, 2);
  const feeler::Cloud<float> quarter = subsample(frame, 640, 4);
  REQUIRE(quarter.size() == 160 * 120);
  const auto same = [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {  // NaN pixels included
    return std::memcmp(a.data(), b.data(), sizeof(float) * 3) == 0;
  };
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 160; ++u)
      REQUIRE(
          same(quarter[static_cast<std::size_t>(v * 160 + u)], frame[static_cast<std::size_t>(4 * v * 640 + 4 * u)]));
  CHECK_THROWS_AS(subsample(frame, 641, 2), feeler::InvalidArgument);

  const DepthCamera::Settings noisy = with_noise({}, 2.0);
  CHECK(noisy.noise_base_m == doctest::Approx(2 * DepthCamera::Settings{}.noise_base_m));
  CHECK(DepthCamera(noisy).noise_sigma_m(1.5) == doctest::Approx(2 * camera.noise_sigma_m(1.5)));

  feeler::Cloud<float> left = frame;
  occlude_half(left, camera, scene.object, scene.T_world_camera, true);
  const Aabb b = scene.object.bounds();
  const Eigen::Vector3d c = 0.5 * (b.min + b.max) - scene.T_world_camera.translation();
  const double u_c = 525 * c.x() / c.z() + 319.5;
  std::size_t hidden = 0, kept_right = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const auto& p = left[static_cast<std::size_t>(v * 640 + u)];
      if (u < u_c) REQUIRE(std::isnan(p.x()));
      if (u >= u_c && std::isfinite(frame[static_cast<std::size_t>(v * 640 + u)].x())) {
        REQUIRE(p == frame[static_cast<std::size_t>(v * 640 + u)]);
        ++kept_right;
      }
      hidden += u < u_c;
    }
  CHECK(hidden > 0);
  CHECK(kept_right > 0);
}

TEST_CASE("another view of an instance: the same object turned and moved, met head-on") {
  const Scene a = make_scene_view(ObjectKind::CarBody, 5, 0), b = make_scene_view(ObjectKind::CarBody, 5, 1);
  REQUIRE(a.object.bodies.size() == b.object.bodies.size());
  CHECK(a.object.bounds().min.x() != b.object.bounds().min.x());
  // Straight ahead of the camera, at 0.6-0.75 m (+ the lateral offset), stands the car.
  for (const Scene* s : {&a, &b}) {
    double ahead = 1e300;
    for (const auto& body : s->object.bodies)
      if (const auto t = intersect(Ray{{0, -0.3, 0}, {0, 0, 1}}, body.shape)) ahead = std::min(ahead, *t);
    CHECK(ahead >= 0.55);
    CHECK(ahead <= 0.8);
  }
}

TEST_CASE("the HDL-32E and Livox presets: rings of the data sheet, a rosette within its field of view") {
  const LidarSettings h = LidarSettings::hdl32e();
  REQUIRE(h.elevations_deg.size() == 32);
  CHECK(h.elevations_deg.front() == doctest::Approx(10.67));
  CHECK(h.elevations_deg.back() == doctest::Approx(-30.67).epsilon(1e-3));
  const LidarSettings l = LidarSettings::livox_mid40();
  REQUIRE(l.directions_deg.size() == 10000);
  std::set<std::pair<double, double>> distinct;
  double widest = 0;
  for (const auto& d : l.directions_deg) {
    widest = std::max(widest, std::hypot(d[0], d[1]));
    distinct.insert({d[0], d[1]});
  }
  CHECK(widest <= 19.2 + 1e-9);  // the 38.4 degree circle
  CHECK(widest > 19.0);
  CHECK(distinct.size() == l.directions_deg.size());  // a frame never retraces itself
  for (const LidarSettings& s :
       {LidarSettings::hdl64e_kitti(), LidarSettings::hdl32e_nuscenes(), LidarSettings::livox_mid40_robot()})
    CHECK_NOTHROW(SpinningLidar{s});
  LidarSettings bad = l;
  bad.directions_deg.push_back({0, 95});
  CHECK_THROWS_AS(SpinningLidar{bad}, feeler::InvalidArgument);
  bad = h;
  bad.footprint_rays = 17;
  CHECK_THROWS_AS(SpinningLidar{bad}, feeler::InvalidArgument);
}

TEST_CASE("a pattern fires its directions in the sector only: a wall ahead is hit where each direction says") {
  LidarSettings s;
  s.elevations_deg = {0};
  s.range_noise_m = 0, s.dropout = 0;
  s.directions_deg = {{-5, 1}, {0, 0}, {3, -2}, {12, 0}};
  s.azimuth_min_deg = -10, s.azimuth_max_deg = 10;
  const LidarScan scan = SpinningLidar(s).scan(wall_at(6.0, 0), Eigen::Isometry3d::Identity(), 3);
  REQUIRE(scan.points.size() == 3);  // 12 degrees lies outside the sector
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& d = s.directions_deg[i];
    const auto& p = scan.points[i];
    CHECK(p.z() == doctest::Approx(6.0).epsilon(1e-6));
    CHECK(std::atan2(p.x(), p.z()) == doctest::Approx(d[0] * kDeg).epsilon(1e-6).scale(1e-9));
    CHECK(p.y() == doctest::Approx(-6.0 * std::tan(d[1] * kDeg) / std::cos(d[0] * kDeg)).epsilon(1e-5).scale(1e-9));
    CHECK(scan.ring[i] == 0);
  }
}

TEST_CASE("a beam's footprint: it returns from a pole a thin ray misses, and blends an edge with what is behind") {
  // A pole 5 cm in radius, 5 m ahead, its axis 7 cm to the right of the ray: a thin ray passes 2 cm beside it.
  World pole;
  pole.add(Body{Cylinder{{0.07, 0, 5}, Eigen::Vector3d::UnitY(), 0.05, 10}, Material::Rigid});
  LidarSettings s;
  s.elevations_deg = {0};
  s.range_noise_m = 0, s.dropout = 0;
  s.directions_deg = {{0, 0}};
  s.azimuth_min_deg = -1, s.azimuth_max_deg = 1;
  CHECK(SpinningLidar(s).scan(pole, Eigen::Isometry3d::Identity(), 1).points.empty());
  // 1 degree of divergence: the footprint's edge is 4.4 cm off the axis at 5 m, and four edge rays evenly round
  // it always put one within 45 degrees of the pole's side, 3.1 cm or more to the right: it hits.
  s.beam_divergence_deg = 1.0, s.footprint_rays = 4;
  const LidarScan wide = SpinningLidar(s).scan(pole, Eigen::Isometry3d::Identity(), 1);
  REQUIRE(wide.points.size() == 1);
  CHECK(wide.points[0].z() > 4.9f);
  CHECK(wide.points[0].z() < 5.0f);
  // A wall edge: a near wall covering x < 1 cm at 5 m, a far wall 0.3 m behind it. Straddling the edge, the hits
  // of the centre and the edge rays within echo_blend_m of the nearest average: the range lies between the two.
  World edge;
  edge.add(Body{Box{Eigen::Vector3d(-4.99, 0, 5.05), Eigen::Matrix3d::Identity(), {5, 5, 0.05}}, Material::Rigid});
  edge.add(Body{Box{Eigen::Vector3d(0, 0, 5.35), Eigen::Matrix3d::Identity(), {10, 5, 0.05}}, Material::Rigid});
  s.echo_blend_m = 0.5;
  double lo = 1e9, hi = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const LidarScan m = SpinningLidar(s).scan(edge, Eigen::Isometry3d::Identity(), seed);
    REQUIRE(m.points.size() == 1);
    lo = std::min(lo, double(m.points[0].norm())), hi = std::max(hi, double(m.points[0].norm()));
  }
  CHECK(lo > 5.0 - 1e-4);  // never nearer than the near wall, never farther than the far one
  CHECK(hi < 5.3 + 1e-3);
  CHECK(hi - lo > 0.05);  // the share of the footprint on each wall varies with the seeded start
  s.echo_blend_m = 0;     // no blending: the first surface's range
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    CHECK(SpinningLidar(s).scan(edge, Eigen::Isometry3d::Identity(), seed).points[0].norm() ==
          doctest::Approx(5.0).epsilon(1e-3));
}

TEST_CASE("a LiDAR view turned further: the same object seen obliquely, and refused settings") {
  LidarViewSettings turned;
  turned.extra_yaw_deg = 60;
  const LidarView a = lidar_view(ObjectKind::Wall, 4, 0, LidarSettings::vlp16());
  const LidarView b = lidar_view(ObjectKind::Wall, 4, 0, LidarSettings::vlp16(), turned);
  CHECK(a.segment != b.segment);
  CHECK(lidar_view(ObjectKind::Wall, 4, 0, LidarSettings::vlp16(), turned).segment == b.segment);
  turned.extra_yaw_deg = -1;
  CHECK_THROWS_AS(lidar_view(ObjectKind::Wall, 4, 0, LidarSettings::vlp16(), turned), feeler::InvalidArgument);
}

TEST_CASE(
    "a LiDAR view turned at least so far: a wall along the ray is deep and narrow, one face on wide and shallow") {
  // The kind's two seeded turns move a wall at most 2 x 0.3 rad (34 degrees) off the asked-for direction: face on
  // it stays wider than deep, turned a full 90 degrees deeper than wide.
  LidarViewSettings along;
  along.extra_yaw_deg = along.min_extra_yaw_deg = 90;
  const auto extent = [](const feeler::Cloud<float>& c) {
    float x0 = 1e9f, x1 = -1e9f, z0 = 1e9f, z1 = -1e9f;
    for (const auto& p : c)
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), z0 = std::min(z0, p.z()), z1 = std::max(z1, p.z());
    return std::pair{x1 - x0, z1 - z0};
  };
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    CAPTURE(seed);
    const auto [fx, fz] = extent(lidar_view(ObjectKind::Wall, seed, 0, LidarSettings::vlp16()).segment);
    const auto [tx, tz] = extent(lidar_view(ObjectKind::Wall, seed, 0, LidarSettings::vlp16(), along).segment);
    CHECK(fx > fz);
    CHECK(tz > tx);
  }
  // Turned 60 degrees either way (26 to 94 from face on after the kind's turns): every wall runs away from the
  // sensor (without the minimum some would stand face on), and its far end lies to one side of its near end or
  // to the other.
  LidarViewSettings sixty;
  sixty.extra_yaw_deg = sixty.min_extra_yaw_deg = 60;
  int left = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    CAPTURE(seed);
    const LidarView v = lidar_view(ObjectKind::Wall, seed, 0, LidarSettings::vlp16(), sixty);
    const auto [x, z] = extent(v.segment);
    CHECK(z > 0.3f * x);  // tan(25.6 degrees) = 0.48, less the visible part's ends
    float near_x = 0, near_z = 1e9f, far_x = 0, far_z = -1e9f;
    for (const auto& p : v.segment) {
      if (p.z() < near_z) near_z = p.z(), near_x = p.x();
      if (p.z() > far_z) far_z = p.z(), far_x = p.x();
    }
    left += far_x < near_x;
  }
  CHECK(left > 0);
  CHECK(left < 16);
  along.min_extra_yaw_deg = 91;  // more than extra_yaw_deg
  CHECK_THROWS_AS(lidar_view(ObjectKind::Wall, 4, 0, LidarSettings::vlp16(), along), feeler::InvalidArgument);
  along.min_extra_yaw_deg = -1;
  CHECK_THROWS_AS(lidar_view(ObjectKind::Wall, 4, 0, LidarSettings::vlp16(), along), feeler::InvalidArgument);
  along.min_extra_yaw_deg = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(lidar_view(ObjectKind::Wall, 4, 0, LidarSettings::vlp16(), along), feeler::InvalidArgument);
}

TEST_CASE("a LiDAR view's range with a median: half of the views on each side of it, each half even") {
  // A wall 5-22 m away returns enough points for min_points = 1, so each view keeps its drawn range.
  LidarViewSettings skewed;
  skewed.min_range_m = 5;
  skewed.max_range_m = 22;
  skewed.median_range_m = 20;
  skewed.min_points = 1;
  LidarViewSettings even = skewed;
  even.median_range_m = 0;
  int below_skewed = 0, below_even = 0;
  double sum_below = 0, sum_above = 0;
  for (std::uint64_t view = 0; view < 100; ++view) {
    const LidarView a = lidar_view(ObjectKind::Wall, 3, view, LidarSettings::vlp16(), skewed);
    const LidarView b = lidar_view(ObjectKind::Wall, 3, view, LidarSettings::vlp16(), even);
    CHECK(a.range_m >= 5);
    CHECK(a.range_m <= 22);
    (a.range_m < 20 ? sum_below : sum_above) += a.range_m;
    below_skewed += a.range_m < 20;
    below_even += b.range_m < 20;
    // One draw either way: the offset and the turn drawn after the range are the same.
    CHECK(a.object.bounds().min.x() == b.object.bounds().min.x());
    CHECK(a.object.bounds().max.x() == b.object.bounds().max.x());
  }
  CHECK(below_skewed >= 38);  // half of 100 (binomial: 2.4 standard deviations either way)
  CHECK(below_skewed <= 62);
  CHECK(below_even >= 76);                                                // even: 15 of the 17 metres lie below 20
  CHECK(sum_below / below_skewed == doctest::Approx(12.5).epsilon(0.1));  // each half even: its middle
  CHECK(sum_above / (100 - below_skewed) == doctest::Approx(21).epsilon(0.02));
  skewed.median_range_m = 5;  // the ends are medians too
  CHECK_NOTHROW(lidar_view(ObjectKind::Wall, 3, 0, LidarSettings::vlp16(), skewed));
  skewed.median_range_m = 22;
  CHECK_NOTHROW(lidar_view(ObjectKind::Wall, 3, 0, LidarSettings::vlp16(), skewed));
  skewed.median_range_m = 4;  // below min_range_m
  CHECK_THROWS_AS(lidar_view(ObjectKind::Wall, 3, 0, LidarSettings::vlp16(), skewed), feeler::InvalidArgument);
  skewed.median_range_m = 23;  // above max_range_m
  CHECK_THROWS_AS(lidar_view(ObjectKind::Wall, 3, 0, LidarSettings::vlp16(), skewed), feeler::InvalidArgument);
  skewed.median_range_m = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(lidar_view(ObjectKind::Wall, 3, 0, LidarSettings::vlp16(), skewed), feeler::InvalidArgument);
  even.max_range_m = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(lidar_view(ObjectKind::Wall, 3, 0, LidarSettings::vlp16(), even), feeler::InvalidArgument);
}
