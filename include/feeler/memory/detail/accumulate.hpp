// Hot loops of the built-in metrics: weighted L1, L1, squared L2 sums over a descriptor (paper II.D).
#pragma once

// Hand-written SSE2 (the x86-64 baseline, no -march needed) because GCC 12 does not vectorise the
// two-records-at-once loop that shares the query and weight loads; other targets get a portable loop.
// Single and paired versions add in exactly the same order, so every index sees bit-identical distances.

#include <cmath>
#include <cstddef>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

#if defined(__SSE2__)

template <Term T>
inline __m128 term_vec(__m128 q, const float* x, const float* w, std::size_t i) {
  const __m128 d = _mm_sub_ps(q, _mm_loadu_ps(x + i));
  if constexpr (T == Term::Square) {
    return _mm_mul_ps(d, d);
  } else {
    const __m128 a = _mm_and_ps(d, _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff)));
    if constexpr (T == Term::Abs)
      return a;
    else
      return _mm_mul_ps(_mm_loadu_ps(w + i), a);
  }
}

inline float hsum(__m128 v) {
  alignas(16) float t[4];
  _mm_store_ps(t, v);
  return (t[0] + t[2]) + (t[1] + t[3]);
}

/// sum_i term(q_i, x_i): two 4-lane accumulators over blocks of 8, then blocks of 4, then scalars.
template <Term T>
inline float reduce(const float* q, const float* x, const float* w, std::size_t dim) {
  __m128 a0 = _mm_setzero_ps(), a1 = _mm_setzero_ps();
  std::size_t i = 0;
  for (; i + 8 <= dim; i += 8) {
    a0 = _mm_add_ps(a0, term_vec<T>(_mm_loadu_ps(q + i), x, w, i));
    a1 = _mm_add_ps(a1, term_vec<T>(_mm_loadu_ps(q + i + 4), x, w, i + 4));
  }
  for (; i + 4 <= dim; i += 4) a0 = _mm_add_ps(a0, term_vec<T>(_mm_loadu_ps(q + i), x, w, i));
  float r = hsum(_mm_add_ps(a0, a1));
  for (; i < dim; ++i) r += term_scalar<T>(q[i], x[i], w, i);
  return r;
}

/// The same for two records against one query, sharing the query (and weight) loads.
template <Term T>
inline void reduce_pair(const float* q, const float* x0, const float* x1, const float* w, std::size_t dim, float& r0,
                        float& r1) {
  __m128 a0 = _mm_setzero_ps(), a1 = _mm_setzero_ps(), b0 = _mm_setzero_ps(), b1 = _mm_setzero_ps();
  std::size_t i = 0;
  for (; i + 8 <= dim; i += 8) {
    const __m128 q0 = _mm_loadu_ps(q + i), q1 = _mm_loadu_ps(q + i + 4);
    a0 = _mm_add_ps(a0, term_vec<T>(q0, x0, w, i));
    a1 = _mm_add_ps(a1, term_vec<T>(q1, x0, w, i + 4));
    b0 = _mm_add_ps(b0, term_vec<T>(q0, x1, w, i));
    b1 = _mm_add_ps(b1, term_vec<T>(q1, x1, w, i + 4));
  }
  for (; i + 4 <= dim; i += 4) {
    const __m128 q0 = _mm_loadu_ps(q + i);
    a0 = _mm_add_ps(a0, term_vec<T>(q0, x0, w, i));
    b0 = _mm_add_ps(b0, term_vec<T>(q0, x1, w, i));
  }
  r0 = hsum(_mm_add_ps(a0, a1));
  r1 = hsum(_mm_add_ps(b0, b1));
  for (; i < dim; ++i) {
    r0 += term_scalar<T>(q[i], x0[i], w, i);
    r1 += term_scalar<T>(q[i], x1[i], w, i);
  }
}

#else

/// Portable: eight independent accumulators so the compiler can vectorise and hide the add latency.
template <Term T>
inline float reduce(const float* q, const float* x, const float* w, std::size_t dim) {
  float acc[8] = {};
  std::size_t i = 0;
  for (; i + 8 <= dim; i += 8)
    for (std::size_t j = 0; j < 8; ++j) acc[j] += term_scalar<T>(q[i + j], x[i + j], w, i + j);
  float r = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
  for (std::size_t k = 0; k < dim % 8; ++k) r += term_scalar<T>(q[i + k], x[i + k], w, i + k);
  return r;
}

template <Term T>
inline void reduce_pair(const float* q, const float* x0, const float* x1, const float* w, std::size_t dim, float& r0,
                        float& r1) {
  r0 = reduce<T>(q, x0, w, dim);
  r1 = reduce<T>(q, x1, w, dim);
}

#endif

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
