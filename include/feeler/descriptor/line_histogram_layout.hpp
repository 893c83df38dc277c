// The line histogram's layout (paper II.C: j = 4 h_x values per object), metric-major:
// [N_0..N_{L-1}, W_0..W_{L-1}, P_0..P_{L-1}, rho_0..rho_{L-1}], line 0 = top (smallest y).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "feeler/core/check.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"

namespace feeler {

/// The four per-line metrics (thesis notation N, W, P, rho), in storage order.
enum class LineMetric : std::size_t {
  clusters = 0,        ///< N: number of clusters (maximal runs of occupied bins) in the line
  widest_cluster = 1,  ///< W: width in bins of the widest cluster
  cluster_points = 2,  ///< P: points in the most populated cluster
  density = 3,         ///< rho: points in the line / bins in the line
};

inline constexpr std::size_t kLineMetricCount = 4;

/// Number of floats in a descriptor of `lines` lines.
constexpr std::size_t descriptor_dimension(std::size_t lines) { return kLineMetricCount * lines; }

/// The DescriptorLayout of a columns x lines line histogram over `window` (its id names the grid and the
/// window, so memories never mix histograms of other grids). Blocks N, W, P, rho of `lines` values each, with
/// the paper's equal weights (it gives none) and a nominal scale of 0.1 (the values are ratios in [0, 1]).
inline DescriptorLayout line_histogram_layout(std::size_t columns, std::size_t lines, const std::string& window) {
  DescriptorLayout l{"line_histogram",
                     "v1:" + std::to_string(columns) + "x" + std::to_string(lines) + ":" + window,
                     descriptor_dimension(lines),
                     {}};
  const char* names[kLineMetricCount] = {"N", "W", "P", "rho"};
  for (std::size_t m = 0; m < kLineMetricCount; ++m) l.blocks.push_back({names[m], m * lines, lines, 0.25f, 0.1f});
  return l;
}

/// Position of metric `m` of line `line` in a descriptor of `lines` lines.
constexpr std::size_t descriptor_index(LineMetric m, std::size_t line, std::size_t lines) {
  return static_cast<std::size_t>(m) * lines + line;
}

/// Named read access to a descriptor stored contiguously in the layout above (non-owning).
class DescriptorView {
 public:
  DescriptorView() = default;
  /// `values.size()` must be a multiple of 4; lines = values.size() / 4.
  explicit DescriptorView(std::span<const float> values) : values_(values) {
    FEELER_CHECK(values.size() % kLineMetricCount == 0, "DescriptorView", "size is not a multiple of 4 metrics");
  }

  std::size_t lines() const { return values_.size() / kLineMetricCount; }
  std::span<const float> values() const { return values_; }
  /// The `lines()` values of one metric, top line first.
  std::span<const float> metric(LineMetric m) const {
    return values_.subspan(static_cast<std::size_t>(m) * lines(), lines());
  }
  float at(LineMetric m, std::size_t line) const {
    FEELER_CHECK(line < lines(), "DescriptorView::at", "line index out of range");
    return metric(m)[line];
  }
  float clusters(std::size_t line) const { return at(LineMetric::clusters, line); }
  float widest_cluster(std::size_t line) const { return at(LineMetric::widest_cluster, line); }
  float cluster_points(std::size_t line) const { return at(LineMetric::cluster_points, line); }
  float density(std::size_t line) const { return at(LineMetric::density, line); }

 private:
  std::span<const float> values_;
};

}  // namespace feeler
