// The descriptor layout the memory expects: runtime dimension, metric-major blocks N, W, P, rho (paper II.C-D).
#pragma once

#include <cmath>
#include <cstddef>
#include <span>
#include <string>

#include "feeler/core/check.hpp"

namespace feeler {

/// The four per-line metrics of the paper's descriptor, in the order their blocks are stored.
enum class DescriptorMetric : unsigned char { N = 0, W = 1, P = 2, Rho = 3 };
inline constexpr std::size_t kDescriptorMetrics = 4;

/// Metric-major layout: [N_0..N_{L-1}, W_0..W_{L-1}, P_0..P_{L-1}, rho_0..rho_{L-1}], every value in
/// [0,1]. The memory only needs the dimension; it never includes the descriptor headers.
struct DescriptorLayout {
  std::size_t dim = 56;  ///< 4 x lines; paper: 4 x 14 = 56

  std::size_t lines() const { return dim / kDescriptorMetrics; }
  /// Index of metric `m` on line `line` in a descriptor of this layout.
  std::size_t index(DescriptorMetric m, std::size_t line) const { return static_cast<std::size_t>(m) * lines() + line; }
  /// Journal code of the layout (format field): 1 = metric-major N, W, P, rho.
  static constexpr unsigned layout_code = 1;

  void validate(const char* where) const {
    FEELER_CHECK(dim > 0 && dim % kDescriptorMetrics == 0, where,
                 "descriptor dim must be a positive multiple of 4 (N, W, P, rho per line), got " + std::to_string(dim));
  }
};

namespace detail {
/// Bad descriptors are refused here, once, so the hot loops need no checks: size, finiteness, [0,1].
inline void check_descriptor(std::span<const float> d, std::size_t dim, const char* where) {
  FEELER_CHECK(d.size() == dim, where,
               "descriptor has " + std::to_string(d.size()) + " values, the memory expects " + std::to_string(dim));
  for (std::size_t i = 0; i < d.size(); ++i) {
    FEELER_CHECK(std::isfinite(d[i]) && d[i] >= 0.0f && d[i] <= 1.0f, where,
                 "descriptor value " + std::to_string(i) + " is " + std::to_string(d[i]) + ", outside [0,1]");
  }
}
}  // namespace detail

}  // namespace feeler
