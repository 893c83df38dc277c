// The time source the plan executor measures moves with (paper II.F execution): steady_clock by
// default, injectable so tests and simulators can script time.
#pragma once

#include <chrono>
#include <concepts>

namespace feeler {

/// A clock: `now_s()`, seconds since any fixed origin, never decreasing.
template <class C>
concept ProbeClock = requires(C& clock) {
  { clock.now_s() } -> std::convertible_to<double>;
};

struct SteadyClock {
  double now_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
};

}  // namespace feeler
