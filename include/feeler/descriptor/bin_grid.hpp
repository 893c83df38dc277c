// Read access to the raw columns x lines bin counts behind a descriptor (paper II.C's 16 x 14 histogram).
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>

#include "feeler/core/check.hpp"

namespace feeler {

/// Bin counts stored line by line: bins[line * columns + column]; line 0 is the top (smallest y), column 0
/// the left (smallest x). Non-owning.
class BinGridView {
 public:
  BinGridView() = default;
  BinGridView(std::span<const std::uint32_t> bins, std::size_t columns, std::size_t lines)
      : bins_(bins), columns_(columns), lines_(lines) {
    FEELER_CHECK(bins.size() == columns * lines, "BinGridView", "bins.size() must equal columns * lines");
  }

  std::size_t columns() const { return columns_; }
  std::size_t lines() const { return lines_; }
  std::span<const std::uint32_t> bins() const { return bins_; }
  /// The `columns()` counts of one line, left to right.
  std::span<const std::uint32_t> line(std::size_t l) const {
    FEELER_CHECK(l < lines_, "BinGridView::line", "line index out of range");
    return bins_.subspan(l * columns_, columns_);
  }
  std::uint32_t at(std::size_t column, std::size_t l) const {
    FEELER_CHECK(column < columns_, "BinGridView::at", "column index out of range");
    return line(l)[column];
  }
  /// Points in the grid (== DescriptorCounts::used).
  std::size_t total() const { return std::accumulate(bins_.begin(), bins_.end(), std::size_t{0}); }

 private:
  std::span<const std::uint32_t> bins_;
  std::size_t columns_ = 0;
  std::size_t lines_ = 0;
};

}  // namespace feeler
