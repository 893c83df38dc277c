// The metric concepts a memory recalls with: a distance, optionally separable for kd-trees, optionally
// fitted to the memory's own records (paper II.D).
#pragma once

#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace feeler {

/// A Metric compares two descriptors of `dim` floats (any finite values):
///   - `m.distance(a, b, dim)` returns d >= 0, symmetric, 0 for identical descriptors;
///   - `M::name` is a short static name written into journal headers.
/// Queries are const and must be safe to call from several threads at once.
/// A brute-force index accepts any Metric; the memory turns distances into similarities with its
/// similarity policy (memory/similarity.hpp).
template <class M>
concept Metric = requires(const M& m, const float* a, const float* b, std::size_t dim) {
  { m.distance(a, b, dim) } -> std::same_as<float>;
  { M::name } -> std::convertible_to<std::string_view>;
};

/// A SeparableMetric is a sum of per-dimension terms followed by a monotone map to the distance
/// (what nanoflann's metric adaptors call evalMetric / accum_dist):
///   - `m.term(x, y, i)`: the non-negative contribution of dimension i, x and y its two values;
///   - `m.accumulate(a, b, dim)`: the sum of the terms over all dimensions (the hot loop);
///   - `m.to_distance(acc)`: the non-decreasing map from that sum to d,
///     with `distance(a, b, dim) == to_distance(accumulate(a, b, dim))`.
/// Indices rank by the accumulated sum and convert only the k winners; a kd-tree prunes with the terms,
/// so a kd-tree index requires this concept (checked at compile time).
template <class M>
concept SeparableMetric = Metric<M> &&
    requires(const M& m, const float* a, const float* b, std::size_t dim, float x, std::size_t i) {
  { m.term(x, x, i) } -> std::same_as<float>;
  { m.accumulate(a, b, dim) } -> std::same_as<float>;
  { m.to_distance(x) } -> std::same_as<float>;
};

/// Optional speed-up a SeparableMetric may offer: `m.accumulate_pair(q, x0, x1, dim, r0, r1)` sets r0 and r1 to
/// exactly `accumulate(q, x0, dim)` and `accumulate(q, x1, dim)` (bit for bit), sharing the query loads.
/// The brute-force index then scans two records per step.
template <class M>
concept PairedMetric = SeparableMetric<M> && requires(const M& m, const float* q, std::size_t dim, float& r) {
  m.accumulate_pair(q, q, q, dim, r, r);
};

/// Optional: a metric that learns from the memory's records (per-dimension scales, for instance).
/// `m.fit(rows)` receives a deterministic sample of the live records' descriptors (all of them up to the
/// memory's fit sample size) after every change; the result must depend on the set of rows only, not on
/// their order, so a reloaded memory recalls exactly as before. A kd-tree stays valid across fits: it
/// splits on raw values and prunes with the current terms.
template <class M>
concept FittedMetric = Metric<M> && requires(M& m, std::span<const float* const> rows) {
  m.fit(rows);
};

/// Optional: `m.settings_id()` describes the metric's settings in one line (journals store it).
template <class M>
concept DescribedMetric = Metric<M> && requires(const M& m) {
  { m.settings_id() } -> std::convertible_to<std::string>;
};

/// The settings text of any metric ("" when it says nothing).
template <Metric M>
std::string metric_settings_id(const M& m) {
  if constexpr (DescribedMetric<M>)
    return m.settings_id();
  else
    return {};
}

}  // namespace feeler
