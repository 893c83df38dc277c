// What a robot codebase already has: its own point and frame types (here a depth camera's), made a
// feeler point cloud by one CloudTraits specialisation. Nothing is copied: feeler reads the frame in place.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <feeler/cloud/traits.hpp>

namespace robot {

struct DepthPoint {
  float x, y, z;       // metres, camera frame: x right, y down, z forward; NaN where the sensor saw nothing
  std::uint32_t rgba;  // whatever else the driver delivers
};

struct DepthFrame {
  std::vector<DepthPoint> points;
  double stamp_s = 0;
};

}  // namespace robot

template <>
struct feeler::CloudTraits<robot::DepthFrame> {
  using Scalar = float;
  static std::size_t size(const robot::DepthFrame& f) { return f.points.size(); }
  static feeler::Point3<float> point(const robot::DepthFrame& f, std::size_t i) {
    return {f.points[i].x, f.points[i].y, f.points[i].z};
  }
};
