// RadiusGrid against a full scan: every neighbour within the radius and none beyond, for an object-sized cloud,
// a sparse wide one, coordinates beyond 32-bit cells (every query a scan), queries off the indexed points, and
// an empty cloud.
#include <doctest/doctest.h>

#include <algorithm>
#include <feeler/cloud/radius_grid.hpp>
#include <feeler/core/random.hpp>
#include <vector>

using namespace feeler;

namespace {
void check(const Cloud<float>& pts, float r, SplitMix64& g, float spread) {
  const RadiusGrid<float> grid(pts, r);
  for (int q = 0; q < 200; ++q) {
    Point3<float> c;
    if (q % 2 && !pts.empty()) {
      c = pts[g.below(pts.size())];
    } else {  // drawn into locals: the order of a call's arguments is unspecified
      const float z = g.uniformf(), y = g.uniformf(), x = g.uniformf();
      c = spread * Point3<float>(x, y, z);
    }
    std::vector<std::uint32_t> got, want;
    grid.for_each_within(c, [&](std::uint32_t j, float d2) {
      got.push_back(j);
      REQUIRE(d2 == doctest::Approx((pts[j] - c).squaredNorm()).epsilon(1e-5));
    });
    for (std::uint32_t j = 0; j < pts.size(); ++j) {
      const float dx = c.x() - pts[j].x(), dy = c.y() - pts[j].y(), dz = c.z() - pts[j].z();
      if ((dx * dx + dy * dy) + dz * dz < r * r) want.push_back(j);
    }
    std::sort(got.begin(), got.end());
    REQUIRE(got == want);
  }
}
}  // namespace

TEST_CASE("RadiusGrid finds exactly the points within the radius") {
  SplitMix64 g(3);
  Cloud<float> object, wide, huge;
  for (int i = 0; i < 2000; ++i) object.push_back({g.uniformf(), g.uniformf(), g.uniformf()});
  for (int i = 0; i < 300; ++i) wide.push_back({1000 * g.uniformf(), 1000 * g.uniformf(), 1000 * g.uniformf()});
  for (int i = 0; i < 100; ++i) huge.push_back({3e9f * g.uniformf(), g.uniformf(), g.uniformf()});
  check(object, 0.1f, g, 1.2f);  // many points per cell
  check(wide, 60.0f, g, 1000);   // about one point per cell
  check(huge, 0.3f, g, 1);       // cell indices beyond 32 bits: scans
  check(Cloud<float>{}, 0.1f, g, 1);
  CHECK_THROWS_AS(RadiusGrid<float>(object, 0.0f), InvalidArgument);
}
