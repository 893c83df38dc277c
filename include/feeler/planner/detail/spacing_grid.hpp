// The accepted targets of the greedy spacing (paper II.E: a point "is only considered if away
// from a 5 cm radius from any other previously selected point"), bucketed in cells of that
// radius so each test looks at 27 cells instead of every accepted target.
#pragma once

#include <cstdint>
#include <vector>

#include "feeler/cloud/cell_grid.hpp"
#include "feeler/cloud/voxel_table.hpp"

namespace feeler::detail {

template <class S>
class SpacingGrid {
 public:
  /// Points must be finite and their cells within 32 bits (the planner checks both first).
  explicit SpacingGrid(S spacing_m) : grid_(spacing_m > 0 ? spacing_m : S(1)), spacing2_(spacing_m * spacing_m) {}

  /// The id (insertion order) of an accepted point closer than the spacing to p, the earliest
  /// accepted when several are, or npos.
  std::uint32_t conflict(const Point3<S>& p) const {
    if (spacing2_ == 0) return VoxelTable::npos;
    const VoxelKey key = *grid_.cell_of(p);
    std::uint32_t best = VoxelTable::npos;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint32_t c = table_.find(CellGrid::offset(key, dx, dy, dz));
          if (c == VoxelTable::npos) continue;
          for (std::uint32_t a = head_[c]; a != VoxelTable::npos; a = next_[a])
            if ((points_[a] - p).squaredNorm() < spacing2_ && a < best) best = a;
        }
    return best;
  }

  /// Accepts p; returns its id.
  std::uint32_t insert(const Point3<S>& p) {
    const auto id = static_cast<std::uint32_t>(points_.size());
    points_.push_back(p);
    next_.push_back(VoxelTable::npos);
    if (spacing2_ == 0) return id;
    const auto [c, inserted] = table_.insert(*grid_.cell_of(p));
    if (inserted) head_.push_back(VoxelTable::npos);
    next_[id] = head_[c];
    head_[c] = id;
    return id;
  }

 private:
  CellGrid grid_;
  S spacing2_;
  VoxelTable table_;
  std::vector<std::uint32_t> head_;  // cell -> most recent accepted id in it
  std::vector<std::uint32_t> next_;  // id -> previous accepted id in its cell
  std::vector<Point3<S>> points_;
};

}  // namespace feeler::detail
