// What the mission runner needs from the robot besides the antenna (paper Fig. 3: the robot moves
// towards a waypoint, meets objects and traverses them): a base it can drive and a camera it can read.
#pragma once

#include <concepts>

#include "feeler/cloud/traits.hpp"

namespace feeler {

/// One drive command's outcome, as the base knows it.
struct BaseMotion {
  double commanded_m = 0;  ///< what the base was told to drive
  /// Progress measured independently of the wheels (visual odometry, a localiser, a pose estimate): noisy.
  /// Wheel odometry does not do here: it keeps counting while the wheels slip in a bush.
  double measured_m = 0;
};

/// The base slot: `b.drive(distance_m)` drives forward (synchronous) and reports the motion; `b.stop()`
/// halts it. Turning and path planning stay the caller's: the runner only drives straight through.
template <class B>
concept RobotBase = requires(B& b, double distance_m) {
  { b.drive(distance_m) } -> std::same_as<BaseMotion>;
  b.stop();
};

/// The camera slot: `s.capture()` returns the current depth frame in the camera frame (a float cloud).
template <class S>
concept FrameSource = requires(S& s) {
  { s.capture() } -> FloatCloud;
};

}  // namespace feeler
