// Probe order and target shift of paper II.F: "picking the rightmost point found and
// successively moving the antenna to the closest point", each "translated towards the object's
// centroid by an amount of 5 cm".
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "feeler/cloud/traits.hpp"

namespace feeler {

/// p moved `shift_m` toward `centroid`; a point within shift_m of the centroid lands on it
/// (never overshoots to the far side), and the centroid itself stays put.
template <class S>
Point3<S> shift_toward(const Point3<S>& p, const Point3<S>& centroid, S shift_m) {
  const Point3<S> to_centroid = centroid - p;
  const S distance = to_centroid.norm();
  if (distance <= shift_m) return centroid;
  return p + to_centroid * (shift_m / distance);
}

/// Visiting order of `positions` (in A): the largest x first, then always the nearest unvisited
/// one. Ties (equal x, equal distance) go to the smaller `keys` value, so the order does not
/// depend on the input order when keys are the points' input indices. O(n^2): n is a plan's
/// target count, tens to hundreds.
template <class S>
std::vector<std::uint32_t> rightmost_then_nearest(const std::vector<Point3<S>>& positions,
                                                  const std::vector<std::uint32_t>& keys) {
  const std::size_t n = positions.size();
  std::vector<std::uint32_t> order;
  if (n == 0) return order;
  order.reserve(n);
  std::vector<bool> visited(n, false);
  std::size_t current = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const S x = positions[i].x(), best = positions[current].x();
    if (x > best || (x == best && keys[i] < keys[current])) current = i;
  }
  for (std::size_t step = 0; step < n; ++step) {
    visited[current] = true;
    order.push_back(static_cast<std::uint32_t>(current));
    std::size_t next = n;
    S best_d2 = std::numeric_limits<S>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      if (visited[i]) continue;
      const S d2 = (positions[i] - positions[current]).squaredNorm();
      if (next == n || d2 < best_d2 || (d2 == best_d2 && keys[i] < keys[next])) {
        next = i;
        best_d2 = d2;
      }
    }
    if (next == n) break;
    current = next;
  }
  return order;
}

}  // namespace feeler
