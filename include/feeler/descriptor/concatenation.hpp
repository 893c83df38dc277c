// Several descriptors side by side as one (e.g. the paper's line histogram with the local geometry), their
// blocks keeping their names ("line_histogram.N") and their weights, scaled by each part's weight.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

#include "feeler/cloud/traits.hpp"
#include "feeler/descriptor/descriptor.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"

namespace feeler {

template <Descriptor... Parts>
class Concatenation {
  static_assert(sizeof...(Parts) >= 1, "Concatenation needs at least one descriptor");

 public:
  static constexpr std::size_t kParts = sizeof...(Parts);

  /// Default-constructed parts, each weighing 1 / kParts.
  Concatenation() requires(std::default_initializable<Parts>&&...) : Concatenation(Parts{}...) {}
  /// Each part weighs 1 / kParts of a weighted distance (before its own blocks' weights).
  explicit Concatenation(Parts... parts) : Concatenation(equal_weights(), std::move(parts)...) {}
  /// `part_weights`: each part's share, relative (a weighted metric normalises all block weights).
  Concatenation(const std::array<float, kParts>& part_weights, Parts... parts)
      : parts_(std::move(parts)...), weights_(part_weights) {
    std::vector<WeightedLayout> layouts;
    std::apply([&](const auto&... p) { (layouts.push_back({p.layout(), 1.0f}), ...); }, parts_);
    for (std::size_t i = 0; i < kParts; ++i) layouts[i].weight = weights_[i];
    layout_ = concatenate(layouts);
    layout_.validate("Concatenation");
  }

  const DescriptorLayout& layout() const { return layout_; }
  /// The parts, in order.
  const std::tuple<Parts...>& parts() const { return parts_; }

  template <PointCloud C>
  void describe(const C& cloud, std::span<float> out) const {
    detail::check_output(out, layout_.dimension, "Concatenation::describe");
    std::size_t at = 0;
    std::apply(
        [&](const auto&... p) {
          ((p.describe(cloud, out.subspan(at, p.layout().dimension)), at += p.layout().dimension), ...);
        },
        parts_);
  }

 private:
  static std::array<float, kParts> equal_weights() {
    std::array<float, kParts> w;
    w.fill(1.0f / static_cast<float>(kParts));
    return w;
  }

  std::tuple<Parts...> parts_;
  std::array<float, kParts> weights_;
  DescriptorLayout layout_;
};

}  // namespace feeler
