// Cubic cells a hair larger than a radius, so every pair of points closer than that radius lies
// in the same or in adjacent cells (the exact radius queries of paper II.E's planner use it).
// Public: the radius searches here and the planner's spacing grid share it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "feeler/cloud/voxel_key.hpp"

namespace feeler {

class CellGrid {
 public:
  /// Cells are (1 + 1e-6) * radius wide and keyed in double, so rounding of the key can never
  /// push a pair closer than the radius two cells apart.
  explicit CellGrid(double radius_m) : inverse_cell_(1.0 / (radius_m * (1 + 1e-6))) {}

  /// The cell of p; nullopt when its index leaves 32 bits (or p is not finite).
  template <class S>
  std::optional<VoxelKey> cell_of(const Point3<S>& p) const {
    return voxel_key<double>(p.template cast<double>(), inverse_cell_);
  }

  static VoxelKey offset(const VoxelKey& k, int dx, int dy, int dz) { return {k.x + dx, k.y + dy, k.z + dz}; }

  /// The 13 neighbour offsets lexicographically after (0, 0, 0): visiting them from every cell
  /// visits each unordered pair of adjacent cells exactly once.
  static constexpr std::array<std::array<int, 3>, 13> forward_offsets() {
    std::array<std::array<int, 3>, 13> out{};
    int n = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
          if (dx > 0 || (dx == 0 && (dy > 0 || (dy == 0 && dz > 0)))) out[n++] = {dx, dy, dz};
    return out;
  }

 private:
  double inverse_cell_;
};

}  // namespace feeler
