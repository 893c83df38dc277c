// The mission runner's other two slots, as a robot codebase fills them: a base it can drive
// (`BaseMotion drive(double)`, `stop()`) and a camera it can read (`capture()`). Stand-ins here: a base
// whose measured progress is what it was told, and a camera that replays one frame.
#pragma once

#include <feeler/agent/robot_base.hpp>

#include "robot_types.hpp"

namespace robot {

struct FakeBase {
  int drives = 0;
  feeler::BaseMotion drive(double distance_m) {
    ++drives;
    return {distance_m, distance_m};  // commanded, measured (by odometry that does not slip)
  }
  void stop() {}
};

struct ReplayCamera {
  const DepthFrame* frame;
  const DepthFrame& capture() const { return *frame; }
};

}  // namespace robot
