// The scene check's view cells (agent/scene_check.hpp): a direction ahead of the camera falls in the cell of
// its two angles atan2(x, z) and atan2(y, z), each cut into cells of cell_rad. The check reads some 8,000 points
// of every frame, and two atan2 a point were most of its time: the angle's cell is found instead from the
// tangent u / z against the tangents of the cells' edges, which is the same cell away from an edge, and atan2
// decides the few points near one (and every point, for a cell size with an edge within about 1e-6 of pi/2).
// The cells are those of the atan2 formula, for every point ahead whose x and y are numbers.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "feeler/core/check.hpp"

namespace feeler {

class ViewCells {
 public:
  /// Cells of `cell_rad` (in [0.001, pi]) over the angles [-pi/2, pi/2] of each axis.
  explicit ViewCells(double cell_rad) : cell_rad_(cell_rad) {
    FEELER_CHECK(std::isfinite(cell_rad) && cell_rad >= 1e-3 && cell_rad <= 2 * kHalfPi, "ViewCells",
                 "cell_rad must lie in [0.001, pi]");
    per_axis_ = int(std::ceil(kHalfPi * 2 / cell_rad));
    // Edge k: the smallest angle the formula puts in cell k or above (it is monotone in the angle), found by
    // bisection over the doubles in their order; its tangent is what a point's u / z is compared with.
    for (int k = 1; k < per_axis_; ++k) {
      // pi/2 is in cell k or above: its cell is floor(pi / cell_rad), per_axis_ - 1 at least.
      FEELER_ASSERT(index_of_angle(kHalfPi) >= k);
      std::uint64_t lo = order(-kHalfPi), hi = order(kHalfPi);
      while (lo < hi) {
        const std::uint64_t mid = lo + (hi - lo) / 2;
        if (index_of_angle(from_order(mid)) >= k)
          hi = mid;
        else
          lo = mid + 1;
      }
      edges_.push_back(from_order(lo));
      edge_tan_.push_back(std::tan(edges_.back()));
    }
    // Near pi/2 a tangent no longer separates angles a few roundings apart: every point goes to atan2 then. (The
    // first edge lies cell_rad above -pi/2, its tangent at most about 1 / cell_rad.)
    exact_only_ = !edge_tan_.empty() && edge_tan_.back() > 1e6;
  }

  double cell_rad() const { return cell_rad_; }
  int cells_per_axis() const { return per_axis_; }
  std::size_t size() const { return std::size_t(per_axis_) * std::size_t(per_axis_); }
  /// The cells' edges, ascending: edges()[k - 1] is the smallest angle in cell k or above.
  const std::vector<double>& edges() const { return edges_; }
  /// Whether every point takes atan2: the last edge's tangent exceeds 1e6 (it lies within about 1e-6 of pi/2),
  /// where tangents no longer decide.
  bool exact_only() const { return exact_only_; }

  /// The view cell of direction p (camera frame, z forward): index(atan2(y, z)) * cells_per_axis() +
  /// index(atan2(x, z)), index(a) = clamp(floor((a + pi/2) / cell_rad), 0, cells_per_axis() - 1); -1 unless
  /// z > 0 (behind the camera) and x and y are numbers.
  int cell(const Eigen::Vector3d& p) const {
    if (!(p.z() > 0) || std::isnan(p.x()) || std::isnan(p.y())) return -1;
    return index(p.y(), p.z()) * per_axis_ + index(p.x(), p.z());
  }

  /// The cell by the atan2 formula alone: the reference the tests hold cell() to.
  int cell_by_atan2(const Eigen::Vector3d& p) const {
    if (!(p.z() > 0) || std::isnan(p.x()) || std::isnan(p.y())) return -1;
    return index_of_angle(std::atan2(p.y(), p.z())) * per_axis_ + index_of_angle(std::atan2(p.x(), p.z()));
  }

 private:
  static constexpr double kHalfPi = 1.5707963267948966;
  /// u / z within this share of an edge's tangent t: atan2 decides. Farther, the angle is at least about
  /// 1e-6 |t| / (1 + t^2) from the edge (1e-12 at t = 1e6), thousands of roundings of atan2 and of the quotient.
  static constexpr double kNearEdge = 1e-6;

  int index_of_angle(double a) const {
    return std::clamp(int(std::floor((a + kHalfPi) / cell_rad_)), 0, per_axis_ - 1);
  }
  /// Doubles (not NaN) as unsigned integers in the same order: negative ones reversed below the positive ones.
  static std::uint64_t order(double a) {
    const auto u = std::bit_cast<std::uint64_t>(a);
    return u >> 63 ? ~u : u | (std::uint64_t{1} << 63);
  }
  static double from_order(std::uint64_t k) {
    return std::bit_cast<double>(k >> 63 ? k & ~(std::uint64_t{1} << 63) : ~k);
  }

  int index(double u, double z) const {
    const double t = u / z;
    if (exact_only_ || !std::isfinite(t)) return index_of_angle(std::atan2(u, z));
    const auto above = std::upper_bound(edge_tan_.begin(), edge_tan_.end(), t);  // the first edge above t
    const bool near_above = above != edge_tan_.end() && *above - t <= kNearEdge * std::abs(*above);
    const bool near_below = above != edge_tan_.begin() && t - above[-1] <= kNearEdge * std::abs(above[-1]);
    if (near_above || near_below) return index_of_angle(std::atan2(u, z));
    return int(above - edge_tan_.begin());  // the edges at or below t
  }

  double cell_rad_;
  int per_axis_ = 1;
  std::vector<double> edges_;     // ascending: edge k (k = 1, 2, ...) at [k - 1]
  std::vector<double> edge_tan_;  // their tangents
  bool exact_only_ = false;
};

}  // namespace feeler
