// Write your own descriptor: 36 column heights of the object's silhouette in centimetres (-5 where a column is
// empty) and its width in centimetres, 37 values in [-5, 200]. A Descriptor states its layout and describes
// any PointCloud; the memory, its journal, leave-one-out, weight tuning, the agent and feeler_evaluate's
// evaluation then take it as they take the built-in ones (custom_descriptor.cpp); conformance_test.cpp runs
// the library's descriptor conformance suite on it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"
#include "feeler/descriptor/descriptor.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"

struct SilhouetteProfile {
  feeler::DescriptorLayout layout_{
      "silhouette_profile", "v1", 37, {{"heights", 0, 36, 1.0f, 5.0f}, {"width", 36, 1, 0.5f, 10.0f}}};
  const feeler::DescriptorLayout& layout() const { return layout_; }  // blocks: name, offset, size, weight, nominal

  template <feeler::PointCloud C>  // the object's points, levelled ground frame: a point's height is -y
  void describe(const C& cloud, std::span<float> out) const {
    FEELER_CHECK(out.size() == layout_.dimension, "SilhouetteProfile::describe", "out must hold 37 values");
    float x0 = 1e9f, x1 = -1e9f;
    for (std::size_t i = 0; i < feeler::size(cloud); ++i)
      if (const auto p = feeler::point(cloud, i); p.allFinite())
        x0 = std::min<float>(x0, p.x()), x1 = std::max<float>(x1, p.x());
    std::fill(out.begin(), out.end(), -5.0f);
    out[36] = x1 >= x0 ? std::min(200.0f, 100 * (x1 - x0)) : 0.0f;
    for (std::size_t i = 0; i < feeler::size(cloud); ++i) {
      const auto p = feeler::point(cloud, i);
      if (!p.allFinite()) continue;
      const auto c = std::min<std::size_t>(35, static_cast<std::size_t>(36 * (p.x() - x0) / std::max(x1 - x0, 1e-6f)));
      out[c] = std::clamp(std::max(out[c], -100.0f * static_cast<float>(p.y())), -5.0f, 200.0f);
    }
  }
};
static_assert(feeler::Descriptor<SilhouetteProfile>);
