// The accepted targets of the greedy spacing (paper II.E: a point "is only considered if away
// from a 5 cm radius from any other previously selected point"), bucketed in cells of that
// radius so each test looks at 27 cells instead of every accepted target. The cells of an object's
// box sit in a dense array (27 reads a test, no hashing) when the box is small enough; else a table.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "feeler/cloud/cell_grid.hpp"
#include "feeler/cloud/voxel_table.hpp"
#include "feeler/core/check.hpp"

namespace feeler::detail {

template <class S>
class SpacingGrid {
 public:
  /// Points must be finite and their cells within 32 bits (the planner checks both first).
  explicit SpacingGrid(S spacing_m) : grid_(spacing_m > 0 ? spacing_m : S(1)), spacing2_(spacing_m * spacing_m) {}

  /// At most this many cells (the box's, plus a layer around it) go in the dense array: 256 KB of heads.
  static constexpr std::size_t kDenseCells = std::size_t{1} << 16;

  /// Every point given to conflict and insert from now on lies in the box [lo, hi] (the planner's reachable
  /// candidates): their cells go in a dense array if the box spans at most kDenseCells of them, a layer around
  /// it included. The answers are the table's: the cells are the same, only how they are found differs. Call
  /// before the first insert; a box whose cells leave 32 bits keeps the table.
  void bound(const Point3<S>& lo, const Point3<S>& hi) {
    if (spacing2_ == 0 || !points_.empty()) return;
    const auto first = grid_.cell_of(lo), last = grid_.cell_of(hi);  // cell_of is monotone in each coordinate
    if (!first || !last) return;
    const VoxelKey a = *first, b = *last;  // voxel_key keeps keys 127 inside int32: a - 1 and b + 1 fit
    const auto span = [](std::int32_t from, std::int32_t to) { return std::size_t(std::int64_t{to} - from) + 3; };
    const std::size_t nx = span(a.x, b.x), ny = span(a.y, b.y), nz = span(a.z, b.z);
    if (nx > kDenseCells || ny > kDenseCells || nz > kDenseCells || nx * ny > kDenseCells || nx * ny * nz > kDenseCells)
      return;
    origin_ = CellGrid::offset(a, -1, -1, -1);  // a layer around the box: a neighbour is always inside
    nx_ = nx, ny_ = ny, nz_ = nz;
    dense_.assign(nx * ny * nz, VoxelTable::npos);
    std::size_t k = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
          neighbors_[k++] = (std::ptrdiff_t{dx} * std::ptrdiff_t(ny) + dy) * std::ptrdiff_t(nz) + dz;
  }

  /// The id (insertion order) of an accepted point closer than the spacing to p, the earliest
  /// accepted when several are, or npos.
  std::uint32_t conflict(const Point3<S>& p) const {
    if (spacing2_ == 0) return VoxelTable::npos;
    if (!dense_.empty()) return conflict_in(dense_cell(p), p);
    const VoxelKey key = *grid_.cell_of(p);
    std::uint32_t best = VoxelTable::npos;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint32_t c = table_.find(CellGrid::offset(key, dx, dy, dz));
          if (c != VoxelTable::npos) best = earliest_close(head_[c], p, best);
        }
    return best;
  }

  /// p's cell in the dense array (dense() only): conflict_in and insert_in with it skip finding it again, so
  /// that it can be found ahead, on another thread.
  std::size_t dense_cell(const Point3<S>& p) const { return dense_index(*grid_.cell_of(p)); }
  /// conflict(p), p in the dense array's cell `cell` (dense() only).
  std::uint32_t conflict_in(std::size_t cell, const Point3<S>& p) const {
    std::uint32_t best = VoxelTable::npos;
    const auto at = static_cast<std::ptrdiff_t>(cell);
    for (const std::ptrdiff_t d : neighbors_) best = earliest_close(dense_[static_cast<std::size_t>(at + d)], p, best);
    return best;
  }

  /// Whether bound() put the cells in the dense array.
  bool dense() const { return !dense_.empty(); }

  /// Accepts p; returns its id.
  std::uint32_t insert(const Point3<S>& p) {
    if (spacing2_ != 0 && !dense_.empty()) return insert_in(dense_cell(p), p);
    const auto id = append(p);
    if (spacing2_ == 0) return id;
    std::uint32_t& head = table_head(*grid_.cell_of(p));
    next_[id] = std::exchange(head, id);
    return id;
  }
  /// insert(p), p in the dense array's cell `cell` (dense() only).
  std::uint32_t insert_in(std::size_t cell, const Point3<S>& p) {
    const auto id = append(p);
    next_[id] = std::exchange(dense_[cell], id);
    return id;
  }

 private:
  std::uint32_t append(const Point3<S>& p) {
    const auto id = static_cast<std::uint32_t>(points_.size());
    points_.push_back(p);
    next_.push_back(VoxelTable::npos);
    return id;
  }
  /// The earlier of `best` and the earliest accepted point closer than the spacing to p in the chain from `head`.
  std::uint32_t earliest_close(std::uint32_t head, const Point3<S>& p, std::uint32_t best) const {
    for (std::uint32_t a = head; a != VoxelTable::npos; a = next_[a])
      if ((points_[a] - p).squaredNorm() < spacing2_ && a < best) best = a;
    return best;
  }
  std::size_t dense_index(const VoxelKey& k) const {
    const auto at = [](std::int32_t v, std::int32_t from) { return static_cast<std::size_t>(std::int64_t{v} - from); };
    const std::size_t x = at(k.x, origin_.x), y = at(k.y, origin_.y), z = at(k.z, origin_.z);
    FEELER_ASSERT(x - 1 < nx_ - 2 && y - 1 < ny_ - 2 && z - 1 < nz_ - 2);  // in the box, so its 27 cells are too
    return (x * ny_ + y) * nz_ + z;
  }
  std::uint32_t& table_head(const VoxelKey& k) {
    const auto [c, inserted] = table_.insert(k);
    if (inserted) head_.push_back(VoxelTable::npos);
    return head_[c];
  }

  CellGrid grid_;
  S spacing2_;
  VoxelTable table_;
  std::vector<std::uint32_t> head_;  // cell -> most recent accepted id in it
  std::vector<std::uint32_t> next_;  // id -> previous accepted id in its cell
  std::vector<Point3<S>> points_;
  std::vector<std::uint32_t> dense_;      // after bound(), when small enough: cell -> most recent accepted id in it
  VoxelKey origin_{};                     // the dense array's first cell
  std::size_t nx_ = 0, ny_ = 0, nz_ = 0;  // its extent
  std::ptrdiff_t neighbors_[27] = {};     // the 27 cells around a cell, as offsets in it
};

}  // namespace feeler::detail
