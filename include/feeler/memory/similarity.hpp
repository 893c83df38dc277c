// How a recall turns a neighbour's distance into the similarity it votes with (paper II.D): the paper's
// 1 - d, or a kernel relative to the memory's own spread so that confidences mean the same for any
// descriptor and metric.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <string>
#include <string_view>
#include <type_traits>

#include "feeler/core/check.hpp"

namespace feeler {

namespace detail {
/// A member named uses_spread of any kind (a constant, a function): declared, so it must be right.
template <class S>
concept DeclaresUsesSpread = requires {
  &S::uses_spread;
};
template <class S>
concept UsesSpreadIsBoolConstant = requires {
  requires std::same_as<decltype(S::uses_spread), const bool>;
  typename std::bool_constant<S::uses_spread>;
};
template <class S>
concept MapsDistances = requires(const S& s, float d) {
  { s.similarity(d, d) } -> std::same_as<float>;
  { S::name } -> std::convertible_to<std::string_view>;
  { s.settings_id() } -> std::convertible_to<std::string>;
};
template <class S>
concept StatesSpreadUse = !DeclaresUsesSpread<S> || UsesSpreadIsBoolConstant<S>;
}  // namespace detail

/// A Similarity maps a distance d >= 0 (possibly +inf) and the memory's spread s > 0 (the median distance
/// between a record and its nearest other record, see Memory::spread) to a similarity in [0, 1] that does
/// not increase with d. `S::name` and `settings_id()` are written into journal headers.
/// `static constexpr bool uses_spread = false;` says the map ignores the spread: recalls use it before the
/// memory has a spread, and leave-one-out need not refit the spread for it. Without the member a similarity is
/// taken to read the spread, the safe side (until there is a spread only an exact duplicate is familiar, and
/// leave-one-out refits it). Declared, it must be a bool constant: a function or a variable of that name is
/// refused, never read as "not declared".
template <class S>
concept Similarity = detail::MapsDistances<S> && detail::StatesSpreadUse<S>;

/// Whether similarity S reads the memory's spread: its `uses_spread`, true when it declares none.
template <Similarity S>
inline constexpr bool similarity_uses_spread_v = [] {
  if constexpr (detail::DeclaresUsesSpread<S>)
    return S::uses_spread;
  else
    return true;
}();

/// The paper's similarity, 1 - d, clamped to [0, 1] (exact for the paper's metric, whose d is in [0, 1]).
/// An object unlike anything in memory still gets about 0.5 with the line histogram: thresholds taken
/// from the paper assume this map.
struct OneMinusDistance {
  static constexpr const char* name = "one_minus_distance";
  static constexpr bool uses_spread = false;  ///< leave-one-out need not refit for it
  float similarity(float d, float /*spread*/) const { return d < 1.0f ? 1.0f - std::max(d, 0.0f) : 0.0f; }
  std::string settings_id() const { return {}; }
};

/// exp(-d / (width x s)): 1 for a duplicate, exp(-1/width) at the typical distance between neighbouring
/// records, and towards 0 for an object unlike anything in memory, whatever the descriptor's units.
struct ExponentialSimilarity {
  static constexpr const char* name = "exponential";
  struct Settings {
    /// Kernel width in spreads (not in the paper; docs/decisions.md says how it was chosen).
    float width = 8.0f;
  };

  ExponentialSimilarity() : ExponentialSimilarity(Settings{}) {}
  explicit ExponentialSimilarity(const Settings& s) : settings_(s) {
    FEELER_CHECK(std::isfinite(s.width) && s.width > 0, "ExponentialSimilarity", "width must be finite and > 0");
  }
  const Settings& settings() const { return settings_; }

  float similarity(float d, float spread) const {
    const float x = std::max(d, 0.0f) / (settings_.width * spread);
    return x < 88.0f ? std::exp(-x) : 0.0f;  // exp(-88) is below float's normal range: call it 0 (also for inf)
  }
  std::string settings_id() const {
    char buf[32];
    std::snprintf(buf, sizeof buf, "width=%.9g", static_cast<double>(settings_.width));
    return buf;
  }

 private:
  Settings settings_;
};

}  // namespace feeler
