// The Descriptor conformance suite (descriptor/descriptor.hpp), for your own descriptor as for the built-in
// ones: a valid layout whose blocks tile the vector, exactly `dimension` finite values for any cloud (empty,
// all NaN, one point, a far object, absurd coordinates), values a memory accepts (|v| <= 1e15), the same
// values for float and double clouds and on a second call, different values for different objects, and a
// clear error for an output of the wrong size.
// A doctest header: include it in your doctest test binary, not in the library's users (feeler.hpp does not).
//
//   #include <feeler/testing/descriptor_conformance.hpp>
//   FEELER_DESCRIPTOR_CONFORMANCE_TESTS(MyDescriptor, MyOtherDescriptor)  // default-constructed
//
// or, in a test case of your own, for a descriptor built with its settings:
//   feeler::testing::descriptor_conformance(MyDescriptor(settings));
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"
#include "feeler/core/random.hpp"
#include "feeler/descriptor/descriptor.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"

namespace feeler::testing {

namespace detail {

/// A bush-sized blob standing on the ground (levelled ground frame: height -y), `range_m` ahead.
inline Cloud<double> blob(std::size_t n, double range_m, std::uint64_t seed) {
  SplitMix64 rng(seed);
  Cloud<double> c;
  for (std::size_t i = 0; i < n; ++i) {
    const double z = range_m + rng.uniform(-0.2, 0.2), y = -rng.uniform(0.0, 0.6), x = rng.uniform(-0.3, 0.3);
    c.emplace_back(x, y, z);  // drawn into locals: the order of a call's arguments is unspecified
  }
  return c;
}

inline Cloud<float> as_float(const Cloud<double>& c) {
  Cloud<float> f;
  for (const auto& p : c) f.push_back(p.cast<float>());
  return f;
}

/// dimension finite values, the same from the cloud's float copy and on a second call.
template <Descriptor D>
void check_values(const D& d, const Cloud<double>& cloud) {
  const std::vector<float> a = describe(d, cloud), b = describe(d, as_float(cloud)), again = describe(d, cloud);
  REQUIRE(a.size() == d.layout().dimension);
  for (float v : a) REQUIRE(std::isfinite(v));
  CHECK(a == b);      // the agent describes float clouds, a tool may read double ones: the values must agree
  CHECK(a == again);  // describe is const and keeps no state between calls that changes its output
}

}  // namespace detail

/// The whole suite on descriptor `d`, as doctest checks and subcases (call it inside a test case).
template <Descriptor D>
void descriptor_conformance(const D& d) {
  const DescriptorLayout& l = d.layout();
  REQUIRE_NOTHROW(l.validate("conformance"));
  CHECK(l.id().find(l.name) != std::string::npos);
  std::size_t at = 0;  // the blocks tile [0, dimension) in order
  for (const DescriptorBlock& b : l.blocks) {
    CAPTURE(b.name);
    CHECK(b.offset == at);
    CHECK(b.size > 0);
    CHECK((std::isfinite(b.weight) && b.weight > 0));
    CHECK((std::isfinite(b.nominal_scale) && b.nominal_scale > 0));
    at += b.size;
  }
  CHECK(at == l.dimension);

  SUBCASE("any cloud gives dimension finite values") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    detail::check_values(d, {});
    detail::check_values(d, {{nan, nan, nan}, {0.1, nan, 1.0}});
    detail::check_values(d, {{0.0, -0.2, 1.0}});
    detail::check_values(d, detail::blob(500, 1.0, 1));
    detail::check_values(d, detail::blob(300, 25.0, 2));  // a LiDAR's far object
  }
  SUBCASE("absurd coordinates still give values a memory takes (|v| <= 1e15)") {
    Cloud<double> c = detail::blob(200, 1.0, 4);
    c.emplace_back(0.0, -0.1, 2e18);
    c.emplace_back(-1e30, 0.0, 1.0);
    c.emplace_back(0.1, -3e20, 0.9);
    detail::check_values(d, c);
    for (float v : describe(d, c)) CHECK(std::abs(v) <= 1e15f);
  }
  SUBCASE("different objects give different values") {
    CHECK(describe(d, detail::blob(500, 1.0, 1)) != describe(d, Cloud<double>{{0.0, -0.2, 1.0}}));
  }
  SUBCASE("an output of the wrong size is refused") {
    std::vector<float> small(l.dimension - 1);
    CHECK_THROWS_AS(d.describe(detail::blob(50, 1.0, 3), std::span<float>(small)), InvalidArgument);
  }
}

}  // namespace feeler::testing

/// A test case per descriptor type (default-constructed), each running the whole suite.
#define FEELER_DESCRIPTOR_CONFORMANCE_TESTS(...)                                      \
  TEST_CASE_TEMPLATE("a descriptor meets the Descriptor contract", D_, __VA_ARGS__) { \
    static_assert(::feeler::Descriptor<D_>);                                          \
    ::feeler::testing::descriptor_conformance(D_{});                                  \
  }
