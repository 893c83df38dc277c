// The antenna driver concept: move to a joint target, answer Reached,
// Blocked (with where) or Fault. Real drivers (serial), the simulator and test fakes model it.
#pragma once

#include <concepts>
#include <string>

#include <Eigen/Core>

#include "feeler/antenna/kinematics.hpp"

namespace feeler {

enum class MoveStatus {
  Reached,  ///< the tip got to the target
  Blocked,  ///< something stopped the tip before the target: the haptic cue
  Fault,    ///< the driver could not tell (timeout, hardware or link error): never a label
};

inline const char* to_string(MoveStatus s) {
  switch (s) {
    case MoveStatus::Reached: return "reached";
    case MoveStatus::Blocked: return "blocked";
    case MoveStatus::Fault: return "fault";
  }
  return "unknown";
}

struct MoveResult {
  MoveStatus status = MoveStatus::Fault;
  double blocked_at_extension_m = 0;  ///< Blocked: extension where the tip stopped
  std::string message;                ///< Fault: what went wrong, for the operator
};

/// A driver: `MoveResult move_to(const JointTarget&)`, synchronous, returning when the move ends.
template <class D>
concept AntennaDriver = requires(D& driver, const JointTarget& target) {
  { driver.move_to(target) } -> std::same_as<MoveResult>;
};

}  // namespace feeler
