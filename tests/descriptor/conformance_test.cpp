// Every built-in descriptor through the same checks of the Descriptor contract (descriptor/descriptor.hpp):
// a valid layout whose blocks tile the vector, exactly `dimension` finite values for any cloud (empty, all
// NaN, one point, a far object), the same values for float and double clouds and on a second call, and a
// clear error for an output of the wrong size. A new descriptor joins by adding its type to the list.
#include <doctest/doctest.h>

#include <cmath>
#include <feeler/core/check.hpp>
#include <feeler/core/random.hpp>
#include <feeler/descriptor/concatenation.hpp>
#include <feeler/descriptor/dynamic_line_histogram.hpp>
#include <feeler/descriptor/line_histogram.hpp>
#include <feeler/descriptor/local_geometry.hpp>
#include <limits>
#include <vector>

using namespace feeler;

namespace {

using LineAndGeometry = Concatenation<LineHistogram<>, LocalGeometry>;

// A bush-sized blob standing on the ground (levelled ground frame: height -y), `range_m` ahead.
Cloud<double> blob(std::size_t n, double range_m, std::uint64_t seed) {
  SplitMix64 rng(seed);
  Cloud<double> c;
  for (std::size_t i = 0; i < n; ++i) {
    const double z = range_m + rng.uniform(-0.2, 0.2), y = -rng.uniform(0.0, 0.6), x = rng.uniform(-0.3, 0.3);
    c.emplace_back(x, y, z);  // drawn into locals: the order of a call's arguments is unspecified
  }
  return c;
}

Cloud<float> as_float(const Cloud<double>& c) {
  Cloud<float> f;
  for (const auto& p : c) f.push_back(p.cast<float>());
  return f;
}

template <class D>
void check_values(const D& d, const Cloud<double>& cloud) {
  const std::vector<float> a = describe(d, cloud), b = describe(d, as_float(cloud)), again = describe(d, cloud);
  REQUIRE(a.size() == d.layout().dimension);
  for (float v : a) REQUIRE(std::isfinite(v));
  CHECK(a == b);      // the descriptor sees the same float points either way
  CHECK(a == again);  // describe is const and keeps no state between calls that changes its output
}

}  // namespace

TEST_CASE_TEMPLATE("a descriptor meets the Descriptor contract", D, LineHistogram<>, DynamicLineHistogram<>,
                   LocalGeometry, LineAndGeometry) {
  static_assert(Descriptor<D>);
  const D d{};
  const DescriptorLayout& l = d.layout();
  REQUIRE_NOTHROW(l.validate("conformance"));
  CHECK(l.id().find(l.name) != std::string::npos);
  std::size_t at = 0;  // the blocks tile [0, dimension) in order
  for (const DescriptorBlock& b : l.blocks) {
    CHECK(b.offset == at);
    CHECK(b.size > 0);
    CHECK((std::isfinite(b.weight) && b.weight > 0));
    CHECK((std::isfinite(b.nominal_scale) && b.nominal_scale > 0));
    at += b.size;
  }
  CHECK(at == l.dimension);

  SUBCASE("any cloud gives dimension finite values") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    check_values(d, {});
    check_values(d, {{nan, nan, nan}, {0.1, nan, 1.0}});
    check_values(d, {{0.0, -0.2, 1.0}});
    check_values(d, blob(500, 1.0, 1));
    check_values(d, blob(300, 25.0, 2));  // a LiDAR's far object
  }
  SUBCASE("absurd coordinates still give values a memory takes (|v| <= 1e15)") {  // found by tests/fuzz/cloud
    Cloud<double> c = blob(200, 1.0, 4);
    c.emplace_back(0.0, -0.1, 2e18);
    c.emplace_back(-1e30, 0.0, 1.0);
    c.emplace_back(0.1, -3e20, 0.9);
    check_values(d, c);
    for (float v : describe(d, c)) CHECK(std::abs(v) <= 1e15f);
  }
  SUBCASE("different objects give different values") {
    CHECK(describe(d, blob(500, 1.0, 1)) != describe(d, Cloud<double>{{0.0, -0.2, 1.0}}));
  }
  SUBCASE("an output of the wrong size is refused") {
    std::vector<float> small(l.dimension - 1);
    CHECK_THROWS_AS(d.describe(blob(50, 1.0, 3), std::span<float>(small)), InvalidArgument);
  }
}

TEST_CASE("settings that change the values change the layout id, so memories never mix them") {
  LocalGeometry::Settings s;
  s.radii_m = {0.1f, 0.4f};
  CHECK(LocalGeometry(s).layout().id() != LocalGeometry().layout().id());
  CHECK(LineHistogram<16, 14, FixedWindow>().layout().id() != LineHistogram<>().layout().id());
}
