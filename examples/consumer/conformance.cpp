// Built against an installed feeler by the install test: a descriptor of the consumer's own through the
// installed descriptor conformance suite (feeler/testing/descriptor_conformance.hpp).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <span>

#include <feeler/testing/descriptor_conformance.hpp>

/// The object's finite point count and its highest point (-y), in a memory's range.
struct CountAndTop {
  feeler::DescriptorLayout layout_{"count_and_top", "v1", 2, {{"count", 0, 1, 1.0f, 10.0f}, {"top", 1, 1, 1.0f, 0.1f}}};
  const feeler::DescriptorLayout& layout() const { return layout_; }
  template <feeler::PointCloud C>
  void describe(const C& cloud, std::span<float> out) const {
    FEELER_CHECK(out.size() == 2, "CountAndTop::describe", "out must hold 2 values");
    out[0] = out[1] = 0;
    for (std::size_t i = 0; i < feeler::size(cloud); ++i) {
      const feeler::Point3<float> p = feeler::point(cloud, i).template cast<float>();
      if (!p.allFinite()) continue;
      out[0] += 1;
      out[1] = std::max(out[1], std::clamp(-p.y(), -1e6f, 1e6f));
    }
  }
};

FEELER_DESCRIPTOR_CONFORMANCE_TESTS(CountAndTop)
