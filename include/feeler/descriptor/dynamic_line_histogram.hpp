// The line-histogram object descriptor of paper II.C with its grid size chosen at run time (Settings).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"
#include "feeler/descriptor/bin_grid.hpp"
#include "feeler/descriptor/counts.hpp"
#include "feeler/descriptor/descriptor.hpp"
#include "feeler/descriptor/detail/binning.hpp"
#include "feeler/descriptor/line_histogram_layout.hpp"
#include "feeler/descriptor/line_metrics.hpp"
#include "feeler/descriptor/window.hpp"

namespace feeler {

/// Same descriptor as LineHistogram<columns, lines, Window> (same code underneath, same bin-edge rules), grid
/// size in Settings. counts.used == 0 means "no object" (all-zero descriptor).
template <GridWindow Window = BoundingBoxWindow>
class DynamicLineHistogram {
 public:
  /// Upper bound on columns and on lines; not in the paper, it stops a typo from allocating gigabytes.
  static constexpr std::size_t kMaxBinsPerAxis = 4096;

  struct Settings {
    std::size_t columns = 16;  ///< bins along x (paper: 16)
    std::size_t lines = 14;    ///< bins along y (paper: 14)
    Window window{};           ///< which xy rectangle the grid covers
  };

  struct Result {
    std::vector<float> descriptor;    ///< 4 * lines floats, metric-major, see layout.hpp
    std::vector<std::uint32_t> bins;  ///< bins[line * columns + column]
    std::size_t columns = 0;
    std::size_t lines = 0;
    DescriptorCounts counts;
    XyRect window;  ///< the rectangle the grid covered (all zeros when there was no point to bound)

    std::span<const float> values() const { return descriptor; }
    DescriptorView view() const { return DescriptorView(descriptor); }
    BinGridView grid() const { return {bins, columns, lines}; }
  };

  DynamicLineHistogram() : DynamicLineHistogram(Settings{}) {}
  explicit DynamicLineHistogram(const Settings& settings) : settings_(settings) {
    FEELER_CHECK(settings.columns >= 1 && settings.columns <= kMaxBinsPerAxis, "DynamicLineHistogram",
                 "Settings::columns must be in [1, 4096]");
    FEELER_CHECK(settings.lines >= 1 && settings.lines <= kMaxBinsPerAxis, "DynamicLineHistogram",
                 "Settings::lines must be in [1, 4096]");
    settings_.window.validate();
    layout_ = line_histogram_layout(settings.columns, settings.lines, settings.window.id());
  }

  const Settings& settings() const { return settings_; }
  std::size_t dimension() const { return descriptor_dimension(settings_.lines); }
  /// Name "line_histogram", blocks N, W, P, rho (see line_histogram_layout).
  const DescriptorLayout& layout() const { return layout_; }

  /// The Descriptor interface: compute(cloud)'s descriptor into `out` (dimension() values).
  template <PointCloud C>
  void describe(const C& cloud, std::span<float> out) const {
    detail::check_output(out, dimension(), "DynamicLineHistogram::describe");
    thread_local Result scratch;  // describe is const and reentrant: one scratch result per thread
    compute(cloud, scratch);
    std::copy(scratch.descriptor.begin(), scratch.descriptor.end(), out.begin());
  }

  /// Empty, all non-finite or all clipped input: all-zero descriptor and grid. One point: one occupied bin.
  template <PointCloud C>
  Result compute(const C& cloud) const {
    Result r;
    compute(cloud, r);
    return r;
  }

  /// As compute(cloud), reusing `out`'s storage: no allocation once `out` has held a result of this size.
  template <PointCloud C>
  void compute(const C& cloud, Result& out) const {
    out.columns = settings_.columns;
    out.lines = settings_.lines;
    out.bins.resize(out.columns * out.lines);
    out.descriptor.resize(dimension());
    const auto outcome = detail::bin_points(cloud, settings_.window, out.columns, out.lines, std::span(out.bins));
    out.counts = outcome.counts;
    out.window = outcome.window;
    write_line_descriptor(out.grid(), std::span(out.descriptor));
  }

 private:
  Settings settings_;
  DescriptorLayout layout_;
};

}  // namespace feeler
