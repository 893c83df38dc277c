// Built-in recall metrics: the paper's weighted L1 over N, W, P, rho divided by the lines, plain L1, L2 (paper II.D).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/memory/detail/accumulate.hpp"
#include "feeler/memory/layout.hpp"

namespace feeler {

/// One weight per descriptor metric (paper: "empirically defined scalars" that "sum up to the unity").
/// The paper does not give its values; the default weighs the four metrics equally (not in the paper).
struct MetricWeights {
  float n = 0.25f;    ///< weight of N (clusters per line)
  float w = 0.25f;    ///< weight of W (widest cluster)
  float p = 0.25f;    ///< weight of P (points in the most populated cluster)
  float rho = 0.25f;  ///< weight of rho (line density)

  std::array<float, kDescriptorMetrics> as_array() const { return {n, w, p, rho}; }
  void validate(const char* where) const {
    const auto a = as_array();
    const char* names[] = {"weights.n", "weights.w", "weights.p", "weights.rho"};
    for (std::size_t m = 0; m < a.size(); ++m)
      FEELER_CHECK(std::isfinite(a[m]) && a[m] >= 0.0f, where,
                   std::string(names[m]) + " must be finite and >= 0, got " + std::to_string(a[m]));
    const float sum = a[0] + a[1] + a[2] + a[3];
    FEELER_CHECK(std::fabs(sum - 1.0f) <= 1e-4f, where,
                 "weights n + w + p + rho must sum to 1, got " + std::to_string(sum));
  }
};

/// The paper's metric: d = sum_m w_m * (1/L) * sum_l |a_{m,l} - b_{m,l}|, L = dim / 4 lines. With values
/// in [0,1] and weights summing to 1, d is in [0,1].
class WeightedL1 {
 public:
  static constexpr const char* name = "weighted_l1";
  struct Settings {
    MetricWeights weights{};
  };

  explicit WeightedL1(std::size_t dim) : WeightedL1(dim, Settings{}) {}
  WeightedL1(std::size_t dim, const Settings& s) : settings_(s), per_dim_(dim) {
    DescriptorLayout{dim}.validate("WeightedL1");
    s.weights.validate("WeightedL1");
    const auto w = s.weights.as_array();
    const std::size_t lines = dim / kDescriptorMetrics;
    // Folding 1/L into per-dimension weights keeps the hot loop one multiply-add per value.
    for (std::size_t i = 0; i < dim; ++i)
      per_dim_[i] = w[std::min<std::size_t>(i / lines, 3)] / static_cast<float>(lines);
  }

  const Settings& settings() const { return settings_; }
  std::size_t dim() const { return per_dim_.size(); }

  float term(float x, float y, std::size_t i) const { return per_dim_[i] * std::fabs(x - y); }
  float accumulate(const float* a, const float* b, std::size_t dim) const {
    FEELER_CHECK(dim == per_dim_.size(), "WeightedL1", "dimension differs from the one the metric was built for");
    return detail::reduce<detail::Term::WeightedAbs>(a, b, per_dim_.data(), dim);
  }
  void accumulate_pair(const float* q, const float* x0, const float* x1, std::size_t dim, float& r0, float& r1) const {
    FEELER_CHECK(dim == per_dim_.size(), "WeightedL1", "dimension differs from the one the metric was built for");
    detail::reduce_pair<detail::Term::WeightedAbs>(q, x0, x1, per_dim_.data(), dim, r0, r1);
  }
  float to_distance(float acc) const { return std::clamp(acc, 0.0f, 1.0f); }
  float distance(const float* a, const float* b, std::size_t dim) const { return to_distance(accumulate(a, b, dim)); }

 private:
  Settings settings_;
  std::vector<float> per_dim_;
};

/// Plain L1 mapped to [0,1]: d = (1/dim) * sum_i |a_i - b_i| (the weighted L1 with equal weights, up to rounding).
class L1 {
 public:
  static constexpr const char* name = "l1";
  explicit L1(std::size_t dim) : dim_(dim) { DescriptorLayout{dim}.validate("L1"); }

  std::size_t dim() const { return dim_; }
  float term(float x, float y, std::size_t) const { return std::fabs(x - y); }
  float accumulate(const float* a, const float* b, std::size_t dim) const {
    return detail::reduce<detail::Term::Abs>(a, b, nullptr, dim);
  }
  void accumulate_pair(const float* q, const float* x0, const float* x1, std::size_t dim, float& r0, float& r1) const {
    detail::reduce_pair<detail::Term::Abs>(q, x0, x1, nullptr, dim, r0, r1);
  }
  float to_distance(float acc) const { return std::clamp(acc / static_cast<float>(dim_), 0.0f, 1.0f); }
  float distance(const float* a, const float* b, std::size_t dim) const {
    FEELER_CHECK(dim == dim_, "L1", "dimension differs from the one the metric was built for");
    return to_distance(accumulate(a, b, dim));
  }

 private:
  std::size_t dim_;
};

/// Euclidean distance mapped to [0,1]: d = sqrt(sum_i (a_i - b_i)^2 / dim), i.e. L2 / sqrt(dim), which is 1 only
/// when every value differs by 1. Separable in squared form: the tree accumulates squares, sqrt comes last.
class L2 {
 public:
  static constexpr const char* name = "l2";
  explicit L2(std::size_t dim) : dim_(dim) { DescriptorLayout{dim}.validate("L2"); }

  std::size_t dim() const { return dim_; }
  float term(float x, float y, std::size_t) const { return (x - y) * (x - y); }
  float accumulate(const float* a, const float* b, std::size_t dim) const {
    return detail::reduce<detail::Term::Square>(a, b, nullptr, dim);
  }
  void accumulate_pair(const float* q, const float* x0, const float* x1, std::size_t dim, float& r0, float& r1) const {
    detail::reduce_pair<detail::Term::Square>(q, x0, x1, nullptr, dim, r0, r1);
  }
  float to_distance(float acc) const {
    return std::clamp(std::sqrt(std::max(acc, 0.0f) / static_cast<float>(dim_)), 0.0f, 1.0f);
  }
  float distance(const float* a, const float* b, std::size_t dim) const {
    FEELER_CHECK(dim == dim_, "L2", "dimension differs from the one the metric was built for");
    return to_distance(accumulate(a, b, dim));
  }

 private:
  std::size_t dim_;
};

}  // namespace feeler
