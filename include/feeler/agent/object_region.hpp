// The part of a frame the agent assesses (paper II.C): within the antenna's reach and above the ground,
// and how far ahead it begins.
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>

#include "feeler/cloud/region.hpp"
#include "feeler/cloud/traits.hpp"

// The region type itself, ReachAboveGround (the reach intersected with the half-space above a
// GroundPlane, plus clearance), lives with the other regions in cloud/region.hpp, where the block
// scans give it their fast path (cloud/detail/region_scan.hpp).

namespace feeler {

/// How far ahead of the camera `object_C` begins (camera frame, z forward): the smallest distance of its points
/// along the camera's axis laid flat on `ground` (the axis with its component along the ground's up removed), so
/// a pitched camera measures along the ground as a level one does. This is where the robot sees the object's near
/// side. 0 for an empty object, or when the axis points along the ground's up (no forward direction).
template <PointCloud C>
float nearest_ahead(const C& object_C, const GroundPlane<float>& ground) {
  const Point3<float> axis(0, 0, 1);
  Point3<float> forward = axis - ground.up * ground.up.dot(axis);
  const float norm = forward.norm();
  if (!(norm > 1e-6f) || feeler::size(object_C) == 0) return 0.0f;
  forward /= norm;
  float nearest = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < feeler::size(object_C); ++i)
    nearest = std::min(nearest, forward.dot(Point3<float>(feeler::point(object_C, i).template cast<float>())));
  return nearest;
}

}  // namespace feeler
