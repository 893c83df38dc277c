// Hot loops of the built-in metrics (paper II.D): eight independent accumulators so the compiler
// vectorises with the SSE2 baseline and hides the add latency; written by hand because no
// dependency offers a runtime-dimension weighted L1 reduction.
#pragma once

#include <cmath>
#include <cstddef>

namespace feeler::detail {

inline constexpr std::size_t kLanes = 8;

inline float reduce_lanes(const float (&acc)[kLanes]) {
  return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
}

/// sum_i w_i |a_i - b_i|
inline float weighted_abs_sum(const float* a, const float* b, const float* w, std::size_t dim) {
  float acc[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= dim; i += kLanes)
    for (std::size_t j = 0; j < kLanes; ++j) acc[j] += w[i + j] * std::fabs(a[i + j] - b[i + j]);
  float tail = 0.0f;
  for (std::size_t r = 0; r < dim % kLanes; ++r) tail += w[i + r] * std::fabs(a[i + r] - b[i + r]);
  return reduce_lanes(acc) + tail;
}

/// sum_i |a_i - b_i|
inline float abs_sum(const float* a, const float* b, std::size_t dim) {
  float acc[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= dim; i += kLanes)
    for (std::size_t j = 0; j < kLanes; ++j) acc[j] += std::fabs(a[i + j] - b[i + j]);
  float tail = 0.0f;
  for (std::size_t r = 0; r < dim % kLanes; ++r) tail += std::fabs(a[i + r] - b[i + r]);
  return reduce_lanes(acc) + tail;
}

/// sum_i (a_i - b_i)^2
inline float squared_sum(const float* a, const float* b, std::size_t dim) {
  float acc[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= dim; i += kLanes)
    for (std::size_t j = 0; j < kLanes; ++j) {
      const float e = a[i + j] - b[i + j];
      acc[j] += e * e;
    }
  float tail = 0.0f;
  for (std::size_t r = 0; r < dim % kLanes; ++r) tail += (a[i + r] - b[i + r]) * (a[i + r] - b[i + r]);
  return reduce_lanes(acc) + tail;
}

/// sum_i a_i: the streaming-read baseline the brute-force recall is measured against.
inline float plain_sum(const float* a, std::size_t n) {
  float acc[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t j = 0; j < kLanes; ++j) acc[j] += a[i + j];
  float tail = 0.0f;
  for (std::size_t r = 0; r < n % kLanes; ++r) tail += a[i + r];
  return reduce_lanes(acc) + tail;
}

}  // namespace feeler::detail
