// The line-histogram object descriptor of paper II.C with its grid size fixed at compile time (paper: 16 x 14).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "feeler/cloud/traits.hpp"
#include "feeler/descriptor/bin_grid.hpp"
#include "feeler/descriptor/counts.hpp"
#include "feeler/descriptor/descriptor.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"
#include "feeler/descriptor/detail/binning.hpp"
#include "feeler/descriptor/line_histogram_layout.hpp"
#include "feeler/descriptor/line_metrics.hpp"
#include "feeler/descriptor/window.hpp"

namespace feeler {

/// Paper II.C: "the histogram is composed of 16 x 14 bins" — 16 columns along x, 14 lines along y.
inline constexpr std::size_t kPaperColumns = 16;
inline constexpr std::size_t kPaperLines = 14;

/// Projects an object's points on the camera xy-plane, counts them in a Columns x Lines grid over the window,
/// and describes each line by N, W, P, rho (see write_line_descriptor for the normalisation). No allocation.
/// Bins are half-open [lo, hi) along each axis except the last, which also takes the max edge; an axis of zero
/// width puts every point in its first bin. counts.used == 0 means "no object" (all-zero descriptor).
template <std::size_t Columns = kPaperColumns, std::size_t Lines = kPaperLines, GridWindow Window = BoundingBoxWindow>
class LineHistogram {
  static_assert(Columns >= 1 && Lines >= 1, "LineHistogram needs at least one column and one line");

 public:
  static constexpr std::size_t kColumns = Columns;
  static constexpr std::size_t kLines = Lines;
  static constexpr std::size_t kDimension = descriptor_dimension(Lines);

  struct Settings {
    Window window{};  ///< which xy rectangle the grid covers
  };

  /// The descriptor, the grid behind it, and what happened to each input point.
  struct Result {
    std::array<float, kDimension> descriptor{};         ///< metric-major, see layout.hpp
    std::array<std::uint32_t, Columns * Lines> bins{};  ///< bins[line * Columns + column]
    DescriptorCounts counts;
    XyRect window;  ///< the rectangle the grid covered (all zeros when there was no point to bound)

    std::span<const float> values() const { return descriptor; }
    DescriptorView view() const { return DescriptorView(descriptor); }
    BinGridView grid() const { return {bins, Columns, Lines}; }
  };

  LineHistogram() : LineHistogram(Settings{}) {}
  explicit LineHistogram(const Settings& settings)
      : settings_(settings), layout_(line_histogram_layout(Columns, Lines, settings.window.id())) {
    settings_.window.validate();
  }

  const Settings& settings() const { return settings_; }
  /// Name "line_histogram", blocks N, W, P, rho (see line_histogram_layout).
  const DescriptorLayout& layout() const { return layout_; }

  /// The Descriptor interface: compute(cloud)'s descriptor into `out` (kDimension values).
  template <PointCloud C>
  void describe(const C& cloud, std::span<float> out) const {
    detail::check_output(out, kDimension, "LineHistogram::describe");
    const Result r = compute(cloud);
    std::copy(r.descriptor.begin(), r.descriptor.end(), out.begin());
  }

  /// Empty, all non-finite or all clipped input: all-zero descriptor and grid. One point: one occupied bin.
  template <PointCloud C>
  Result compute(const C& cloud) const {
    Result r;
    const auto outcome = detail::bin_points(cloud, settings_.window, Columns, Lines, std::span(r.bins));
    r.counts = outcome.counts;
    r.window = outcome.window;
    write_line_descriptor(r.grid(), std::span(r.descriptor));
    return r;
  }

 private:
  Settings settings_;
  DescriptorLayout layout_;
};

}  // namespace feeler
