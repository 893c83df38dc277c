// Every built-in descriptor through the installed conformance suite (feeler/testing/descriptor_conformance.hpp,
// which a user's doctest runs on their own descriptor the same way), and what only the built-in ones promise.
#include <doctest/doctest.h>

#include <feeler/descriptor/concatenation.hpp>
#include <feeler/descriptor/dynamic_line_histogram.hpp>
#include <feeler/descriptor/line_histogram.hpp>
#include <feeler/descriptor/local_geometry.hpp>
#include <feeler/testing/descriptor_conformance.hpp>

using namespace feeler;

namespace {
using LineAndGeometry = Concatenation<LineHistogram<>, LocalGeometry>;
}  // namespace

FEELER_DESCRIPTOR_CONFORMANCE_TESTS(LineHistogram<>, DynamicLineHistogram<>, LocalGeometry, LineAndGeometry)

TEST_CASE("settings that change the values change the layout id, so memories never mix them") {
  LocalGeometry::Settings s;
  s.radii_m = {0.1f, 0.4f};
  CHECK(LocalGeometry(s).layout().id() != LocalGeometry().layout().id());
  CHECK(LineHistogram<16, 14, FixedWindow>().layout().id() != LineHistogram<>().layout().id());
}
