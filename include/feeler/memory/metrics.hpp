// Built-in recall metrics (paper II.D): the paper's weighted L1 over a descriptor's blocks, the same with
// per-value scales learned from the memory's records, plain L1 and L2.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"
#include "feeler/memory/detail/accumulate.hpp"

namespace feeler {

namespace detail {

/// The layout's block weights, or the user's (one per block, relative), normalised to sum 1.
inline std::vector<float> block_weights(const DescriptorLayout& layout, std::span<const float> user,
                                        const char* where) {
  layout.validate(where);
  FEELER_CHECK(user.empty() || user.size() == layout.blocks.size(), where,
               "give one weight per block of '" + layout.name + "' (" + std::to_string(layout.blocks.size()) +
                   "), got " + std::to_string(user.size()));
  std::vector<double> w;
  for (std::size_t b = 0; b < layout.blocks.size(); ++b) {
    const double v = user.empty() ? layout.blocks[b].weight : user[b];
    FEELER_CHECK(std::isfinite(v) && v >= 0, where,
                 "weight of block '" + layout.blocks[b].name + "' must be finite and >= 0, got " + std::to_string(v));
    w.push_back(v);
  }
  double sum = 0;
  for (double v : w) sum += v;
  FEELER_CHECK(sum > 0, where, "at least one block weight must be > 0");
  std::vector<float> out;
  for (double v : w) out.push_back(static_cast<float>(v / sum));
  return out;
}

inline std::string number_list(std::span<const float> v) {
  std::string s;
  char buf[32];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.9g", i ? "," : "", static_cast<double>(v[i]));
    s += buf;
  }
  return s;
}

/// sum_i w_i |a_i - b_i| with one weight per value: the kernel both weighted metrics share.
class PerValueL1 {
 public:
  float term(float x, float y, std::size_t i) const { return per_value_[i] * std::fabs(x - y); }
  float accumulate(const float* a, const float* b, std::size_t dim) const {
    check(dim);
    return reduce<Term::WeightedAbs>(a, b, per_value_.data(), dim);
  }
  void accumulate_pair(const float* q, const float* x0, const float* x1, std::size_t dim, float& r0, float& r1) const {
    check(dim);
    reduce_pair<Term::WeightedAbs>(q, x0, x1, per_value_.data(), dim, r0, r1);
  }
  float to_distance(float acc) const { return std::max(acc, 0.0f); }
  float distance(const float* a, const float* b, std::size_t dim) const { return to_distance(accumulate(a, b, dim)); }
  std::size_t dim() const { return per_value_.size(); }
  /// The weight each value's absolute difference gets.
  std::span<const float> per_value_weights() const { return per_value_; }

 protected:
  std::vector<float> per_value_;

 private:
  void check(std::size_t dim) const {
    FEELER_CHECK(dim == per_value_.size(), "metric", "dimension differs from the one the metric was built for");
  }
};

}  // namespace detail

/// The paper's metric over any layout: d = sum_b w_b * (1/|b|) * sum_{i in b} |a_i - b_i|, block weights
/// normalised to sum 1 (paper: "empirically defined scalars" that "sum up to the unity"; it gives no values,
/// so the layout's defaults apply: equal for the line histogram's N, W, P, rho). With the line histogram's
/// values in [0,1], d is in [0,1], as the paper's similarity 1 - d needs.
class WeightedL1 : public detail::PerValueL1 {
 public:
  static constexpr const char* name = "weighted_l1";
  struct Settings {
    std::vector<float> weights{};  ///< one per block, in layout order, relative; empty: the layout's own
  };

  explicit WeightedL1(const DescriptorLayout& layout) : WeightedL1(layout, Settings{}) {}
  WeightedL1(const DescriptorLayout& layout, const Settings& s)
      : weights_(detail::block_weights(layout, s.weights, "WeightedL1")) {
    per_value_.resize(layout.dimension);
    // Folding 1/|b| into per-value weights keeps the hot loop one multiply-add per value.
    for (std::size_t b = 0; b < layout.blocks.size(); ++b)
      for (std::size_t i = 0; i < layout.blocks[b].size; ++i)
        per_value_[layout.blocks[b].offset + i] = weights_[b] / static_cast<float>(layout.blocks[b].size);
  }

  /// The normalised block weights.
  std::span<const float> weights() const { return weights_; }
  Settings settings() const { return {weights_}; }
  std::string settings_id() const { return "weights=" + detail::number_list(weights_); }

 private:
  std::vector<float> weights_;
};

/// The weighted L1 with every value divided by the spread of the memory's records: the median absolute
/// deviation times 1.4826 (the standard deviation of normal data), floored at min_scale_fraction x the
/// block's nominal scale so a value the records never vary in cannot get an infinite weight. Features of
/// different units then mix without hand tuning: d is the weighted mean difference in spreads. The scales
/// are a function of the memory's records (FittedMetric), so a reloaded memory recalls as before.
class ScaledL1 : public detail::PerValueL1 {
 public:
  static constexpr const char* name = "scaled_l1";
  struct Settings {
    std::vector<float> weights{};     ///< one per block, in layout order, relative; empty: the layout's own
    float min_scale_fraction = 0.5f;  ///< floor of a scale, as a fraction of the block's nominal scale
  };

  explicit ScaledL1(const DescriptorLayout& layout) : ScaledL1(layout, Settings{}) {}
  ScaledL1(const DescriptorLayout& layout, const Settings& s)
      : layout_(layout), settings_(s), weights_(detail::block_weights(layout, s.weights, "ScaledL1")) {
    FEELER_CHECK(std::isfinite(s.min_scale_fraction) && s.min_scale_fraction > 0, "ScaledL1",
                 "min_scale_fraction must be finite and > 0");
    scales_.resize(layout.dimension);
    for (const DescriptorBlock& b : layout.blocks)
      std::fill_n(scales_.begin() + static_cast<std::ptrdiff_t>(b.offset), b.size, b.nominal_scale);
    update_weights();
  }

  /// Scales from `rows` (the memory's sample of its records); with fewer than two rows, the nominal scales.
  void fit(std::span<const float* const> rows) {
    std::vector<float> column(rows.size());
    for (const DescriptorBlock& b : layout_.blocks) {
      const float floor = settings_.min_scale_fraction * b.nominal_scale;
      for (std::size_t i = b.offset; i < b.offset + b.size; ++i) {
        if (rows.size() < 2) {
          scales_[i] = b.nominal_scale;
          continue;
        }
        for (std::size_t r = 0; r < rows.size(); ++r) column[r] = rows[r][i];
        const float median = median_of(column);
        for (float& v : column) v = std::fabs(v - median);
        scales_[i] = std::max(1.4826f * median_of(column), floor);
      }
    }
    update_weights();
  }

  std::span<const float> weights() const { return weights_; }
  const Settings& settings() const { return settings_; }
  /// The current scale of every value (nominal scales until fitted).
  std::span<const float> scales() const { return scales_; }
  std::string settings_id() const {
    char buf[48];
    std::snprintf(buf, sizeof buf, ";min_scale_fraction=%.9g", static_cast<double>(settings_.min_scale_fraction));
    return "weights=" + detail::number_list(weights_) + buf;
  }

 private:
  // The median of v (reordered); the mean of the two middle values for an even count. Exact order statistics,
  // so the result depends on the values only, not on their order.
  static float median_of(std::vector<float>& v) {
    const std::size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
    const float hi = v[mid];
    if (v.size() % 2) return hi;
    const float lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
    return static_cast<float>(0.5 * (static_cast<double>(lo) + static_cast<double>(hi)));
  }

  void update_weights() {
    per_value_.resize(layout_.dimension);
    for (std::size_t b = 0; b < layout_.blocks.size(); ++b) {
      const DescriptorBlock& k = layout_.blocks[b];
      for (std::size_t i = k.offset; i < k.offset + k.size; ++i)
        per_value_[i] = weights_[b] / (static_cast<float>(k.size) * scales_[i]);
    }
  }

  DescriptorLayout layout_;
  Settings settings_;
  std::vector<float> weights_;
  std::vector<float> scales_;
};

/// Plain L1 as a mean: d = (1/dim) * sum_i |a_i - b_i|.
class L1 {
 public:
  static constexpr const char* name = "l1";
  explicit L1(const DescriptorLayout& layout) : dim_(layout.dimension) { layout.validate("L1"); }

  std::size_t dim() const { return dim_; }
  float term(float x, float y, std::size_t) const { return std::fabs(x - y); }
  float accumulate(const float* a, const float* b, std::size_t dim) const {
    return detail::reduce<detail::Term::Abs>(a, b, nullptr, dim);
  }
  void accumulate_pair(const float* q, const float* x0, const float* x1, std::size_t dim, float& r0, float& r1) const {
    detail::reduce_pair<detail::Term::Abs>(q, x0, x1, nullptr, dim, r0, r1);
  }
  float to_distance(float acc) const { return std::max(acc, 0.0f) / static_cast<float>(dim_); }
  float distance(const float* a, const float* b, std::size_t dim) const {
    FEELER_CHECK(dim == dim_, "L1", "dimension differs from the one the metric was built for");
    return to_distance(accumulate(a, b, dim));
  }

 private:
  std::size_t dim_;
};

/// Root mean square difference: d = sqrt(sum_i (a_i - b_i)^2 / dim), i.e. L2 / sqrt(dim). Separable in
/// squared form: the tree accumulates squares, the square root comes last.
class L2 {
 public:
  static constexpr const char* name = "l2";
  explicit L2(const DescriptorLayout& layout) : dim_(layout.dimension) { layout.validate("L2"); }

  std::size_t dim() const { return dim_; }
  float term(float x, float y, std::size_t) const { return (x - y) * (x - y); }
  float accumulate(const float* a, const float* b, std::size_t dim) const {
    return detail::reduce<detail::Term::Square>(a, b, nullptr, dim);
  }
  void accumulate_pair(const float* q, const float* x0, const float* x1, std::size_t dim, float& r0, float& r1) const {
    detail::reduce_pair<detail::Term::Square>(q, x0, x1, nullptr, dim, r0, r1);
  }
  float to_distance(float acc) const { return std::sqrt(std::max(acc, 0.0f) / static_cast<float>(dim_)); }
  float distance(const float* a, const float* b, std::size_t dim) const {
    FEELER_CHECK(dim == dim_, "L2", "dimension differs from the one the metric was built for");
    return to_distance(accumulate(a, b, dim));
  }

 private:
  std::size_t dim_;
};

}  // namespace feeler
