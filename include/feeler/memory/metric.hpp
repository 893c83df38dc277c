// The metric concepts a memory recalls with: a distance in [0,1], optionally separable for kd-trees (paper II.D).
#pragma once

#include <concepts>
#include <cstddef>
#include <string_view>

namespace feeler {

/// A Metric compares two descriptors of `dim` floats (each value in [0,1]):
///   - `m.distance(a, b, dim)` returns d in [0,1] (0 = identical); the memory's similarity is s = 1 - d;
///   - `M::name` is a short static name (at most 32 characters) written into journal headers.
/// Queries are const and must be safe to call from several threads at once.
/// A brute-force index accepts any Metric.
template <class M>
concept Metric = requires(const M& m, const float* a, const float* b, std::size_t dim) {
  { m.distance(a, b, dim) } -> std::same_as<float>;
  { M::name } -> std::convertible_to<std::string_view>;
};

/// A SeparableMetric is a sum of per-dimension terms followed by a monotone map to [0,1]
/// (what nanoflann's metric adaptors call evalMetric / accum_dist):
///   - `m.term(x, y, i)`: the non-negative contribution of dimension i, x and y its two values;
///   - `m.accumulate(a, b, dim)`: the sum of the terms over all dimensions (the hot loop);
///   - `m.to_distance(acc)`: the non-decreasing map from that sum to d in [0,1],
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

}  // namespace feeler
