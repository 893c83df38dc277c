// Hot loops of the built-in metrics: weighted L1, L1, squared L2 sums over a descriptor (paper II.D).
#pragma once

// Written once in four-lane vectors (core/simd.hpp: SSE2 on x86-64, NEON on ARM), because GCC 12
// does not vectorise the two-records-at-once loop that shares the query and weight loads. Single
// and paired versions add in exactly the same order, so every index sees bit-identical distances,
// and so does every target.

#include <cmath>
#include <cstddef>

#include "feeler/core/simd.hpp"

namespace feeler::detail {

/// Per-dimension term of a built-in metric.
enum class Term { WeightedAbs, Abs, Square };

template <Term T>
inline float term_scalar(float q, float x, const float* w, std::size_t i) {
  const float d = q - x;
  if constexpr (T == Term::Square)
    return d * d;
  else if constexpr (T == Term::Abs)
    return std::fabs(d);
  else
    return w[i] * std::fabs(d);
}

template <Term T>
FEELER_ALWAYS_INLINE inline simd::Float4 term_vec(const simd::Float4& q, const float* x, const float* w,
                                                  std::size_t i) {
  using simd::Float4, simd::stdx::element_aligned;
  const Float4 d = q - Float4(x + i, element_aligned);
  if constexpr (T == Term::Square)
    return d * d;
  else if constexpr (T == Term::Abs)
    return simd::stdx::abs(d);
  else
    return Float4(w + i, element_aligned) * simd::stdx::abs(d);
}

/// (v0 + v2) + (v1 + v3): the order every reduction ends with.
inline float hsum(const simd::Float4& v) { return (v[0] + v[2]) + (v[1] + v[3]); }

/// sum_i term(q_i, x_i): two 4-lane accumulators over blocks of 8, then blocks of 4, then scalars.
template <Term T>
inline float reduce(const float* q, const float* x, const float* w, std::size_t dim) {
  using simd::Float4, simd::stdx::element_aligned;
  Float4 a0 = 0.0f, a1 = 0.0f;
  std::size_t i = 0;
  for (; i + 8 <= dim; i += 8) {
    a0 += term_vec<T>(Float4(q + i, element_aligned), x, w, i);
    a1 += term_vec<T>(Float4(q + i + 4, element_aligned), x, w, i + 4);
  }
  for (; i + 4 <= dim; i += 4) a0 += term_vec<T>(Float4(q + i, element_aligned), x, w, i);
  float r = hsum(a0 + a1);
  for (; i < dim; ++i) r += term_scalar<T>(q[i], x[i], w, i);
  return r;
}

/// The same for two records against one query, sharing the query (and weight) loads.
template <Term T>
inline void reduce_pair(const float* q, const float* x0, const float* x1, const float* w, std::size_t dim, float& r0,
                        float& r1) {
  using simd::Float4, simd::stdx::element_aligned;
  Float4 a0 = 0.0f, a1 = 0.0f, b0 = 0.0f, b1 = 0.0f;
  std::size_t i = 0;
  for (; i + 8 <= dim; i += 8) {
    const Float4 q0(q + i, element_aligned), q1(q + i + 4, element_aligned);
    a0 += term_vec<T>(q0, x0, w, i);
    a1 += term_vec<T>(q1, x0, w, i + 4);
    b0 += term_vec<T>(q0, x1, w, i);
    b1 += term_vec<T>(q1, x1, w, i + 4);
  }
  for (; i + 4 <= dim; i += 4) {
    const Float4 q0(q + i, element_aligned);
    a0 += term_vec<T>(q0, x0, w, i);
    b0 += term_vec<T>(q0, x1, w, i);
  }
  r0 = hsum(a0 + a1);
  r1 = hsum(b0 + b1);
  for (; i < dim; ++i) {
    r0 += term_scalar<T>(q[i], x0[i], w, i);
    r1 += term_scalar<T>(q[i], x1[i], w, i);
  }
}

/// Asks for the cache lines of `n` floats at `p` (a hint; a no-op where the compiler has no builtin).
inline void prefetch([[maybe_unused]] const float* p, [[maybe_unused]] std::size_t n) {
#if defined(__GNUC__)
  for (std::size_t i = 0; i < n; i += 16) __builtin_prefetch(p + i);
#endif
}

/// sum_i a_i: the streaming-read baseline the brute-force recall is measured against.
inline float plain_sum(const float* a, std::size_t n) {
  float acc[8] = {};
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (std::size_t j = 0; j < 8; ++j) acc[j] += a[i + j];
  float tail = 0.0f;
  for (std::size_t k = 0; k < n % 8; ++k) tail += a[i + k];
  return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7])) + tail;
}

/// sum_i |a_i - b_i| (used by weight tuning on single metric blocks).
inline float abs_sum(const float* a, const float* b, std::size_t dim) { return reduce<Term::Abs>(a, b, nullptr, dim); }

}  // namespace feeler::detail
