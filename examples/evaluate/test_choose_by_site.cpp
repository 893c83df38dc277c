// The offline helpers of feeler_evaluate and feeler_sim_segments: the candidates of the choice by site hold the
// library's default, the cut like the real set's, and the per-segment statistics on shapes computed by hand.
#include <doctest/doctest.h>

#include <cmath>
#include <set>

#include "choose_by_site.hpp"
#include "segment_stats.hpp"
#include "sim_sites.hpp"

using namespace feeler;

TEST_CASE("the candidates of the choice by site are distinct and hold the library's default") {
  const auto variants = feeler_examples::geometry_variants();
  std::set<std::string> names;
  int defaults = 0;
  for (const auto& v : variants) {
    names.insert(v.name);
    defaults += feeler_examples::same_layout(LocalGeometry(v.settings).layout(), LocalGeometry().layout());
  }
  CHECK(names.size() == variants.size());
  CHECK(defaults == 1);
  CHECK_FALSE(
      feeler_examples::same_layout(LocalGeometry(variants.front().settings).layout(), LocalGeometry().layout()));
}

namespace {
// A wall `width` wide and 1 m tall, face on at z = `range` in the levelled ground frame, a `step` grid.
Cloud<float> wall(double width, double range, double step) {
  Cloud<float> c;
  for (double x = -width / 2; x <= width / 2 + 1e-9; x += step)
    for (double h = 0; h <= 1.0 + 1e-9; h += step)
      c.push_back(Point3<float>(static_cast<float>(x), static_cast<float>(-h), static_cast<float>(range)));
  return c;
}
}  // namespace

TEST_CASE("a cut like the real set's: a 1 m wide, 0.7 m tall box, written 0.3-1.0 m ahead with the ground at +0.3") {
  const Cloud<float> w = wall(3.0, 10.0, 0.05);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Cloud<float> cut = feeler_examples::cut_like_real(w, seed);
    REQUIRE(cut.size() >= 20);
    double x0 = 1e9, x1 = -1e9, z0 = 1e9, z1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const auto& p : cut) {
      x0 = std::min<double>(x0, p.x()), x1 = std::max<double>(x1, p.x());
      y0 = std::min<double>(y0, p.y()), y1 = std::max<double>(y1, p.y());
      z0 = std::min<double>(z0, p.z()), z1 = std::max<double>(z1, p.z());
    }
    CHECK(x1 - x0 <= 1.0 + 1e-6);
    CHECK(y0 >= 0.3 - 0.7 - 1e-6);  // 0.7 m above the ground at most
    CHECK(y1 <= 0.3 + 1e-6);
    // Face on, seen along the ray through the cut's centre, at most 1.5 m aside at 10 m: 1 m across spans at most
    // 1.5 / 10 m of depth.
    CHECK(z1 - z0 < 0.15 + 1e-6);
    CHECK(z0 >= 0.3 - 1e-6);
    CHECK(z0 <= 1.0 + 1e-6);
  }
  CHECK(feeler_examples::cut_like_real(wall(0.1, 10.0, 0.1), 1).empty());  // 2 x 8 points below 0.7 m: too few
  CHECK(feeler_examples::cut_like_real({}, 1).empty());
}

TEST_CASE("segment statistics of a wall: no noise, no stragglers, no gaps; its extents") {
  Cloud<float> w = wall(0.8, 0.6, 0.05);  // written as the tools read it: ground at y = 0 after the shift
  const auto s = feeler_examples::segment_stats(w);
  CHECK(s.points == doctest::Approx(17 * 21));
  CHECK(s.noise_m < 1e-6);
  CHECK(s.isolated == 0.0);
  CHECK(s.gaps == 0.0);
  CHECK(s.width_m == doctest::Approx(0.8).epsilon(0.1));
  CHECK(s.top_m == doctest::Approx(1.0).epsilon(1e-5));
  CHECK(s.depth_m == doctest::Approx(0.0).scale(1));
  CHECK(s.near_ground == doctest::Approx(1.0 / 21).epsilon(1e-6));  // of the 21 rows, the one at 0 is below 5 cm
}

TEST_CASE(
    "a like-real site's view settings: its label's ranges and median, and walls and fences turned at least so far") {
  using feeler::sim::ObjectKind;
  const feeler_examples::SimSite site{"test", feeler::sim::LidarSettings::vlp16(), {5, 9}, {3, 14}, {}, 60, 45, 7, 10};
  for (ObjectKind k : {ObjectKind::Wall, ObjectKind::Fence, ObjectKind::MeshFence, ObjectKind::Hedge, ObjectKind::Trunk,
                       ObjectKind::CarBody}) {
    CAPTURE(std::string(feeler::sim::to_string(k)));
    const auto vs = feeler_examples::view_settings(site, k);
    const bool traversable = feeler::sim::is_traversable(k);
    CHECK(vs.min_range_m == (traversable ? 5 : 3));
    CHECK(vs.max_range_m == (traversable ? 9 : 14));
    CHECK(vs.median_range_m == (traversable ? 7 : 10));
    CHECK(vs.extra_yaw_deg == 60);
    const bool structure = k == ObjectKind::Wall || k == ObjectKind::Fence || k == ObjectKind::MeshFence;
    CHECK(vs.min_extra_yaw_deg == (structure ? 45 : 0));
  }
}
