// The depth-source concept the calibrator captures frames from (thesis Algorithm 1, "capture a
// new cloud"): a camera driver, a simulator or a recorded sequence.
#pragma once

#include <type_traits>
#include <utility>

#include "feeler/cloud/traits.hpp"

namespace feeler {

/// `capture()` returns the next frame as a PointCloud in the camera frame C (x right, y down,
/// z forward, metres), invalid pixels NaN or absent; it blocks until a frame taken after the
/// call is available, so a frame captured after a move shows the antenna where it stopped.
template <class D>
concept DepthSource = requires(D& source) {
  { source.capture() } -> PointCloud;
};

/// The cloud type a DepthSource returns.
template <DepthSource D>
using depth_cloud_t = std::remove_cvref_t<decltype(std::declval<D&>().capture())>;

}  // namespace feeler
