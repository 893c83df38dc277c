// The antenna driver concept: move to a joint target, answer Reached,
// Blocked (with where) or Fault. Real drivers (serial), the simulator and test fakes model it.
#pragma once

#include <concepts>
#include <optional>
#include <string>
#include <utility>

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
    case MoveStatus::Reached:
      return "reached";
    case MoveStatus::Blocked:
      return "blocked";
    case MoveStatus::Fault:
      return "fault";
  }
  return "unknown";
}

struct MoveResult {
  MoveStatus status = MoveStatus::Fault;
  double blocked_at_extension_m = 0;  ///< Blocked: extension where the tip stopped
  std::string message;                ///< Fault: what went wrong, for the operator
  /// Blocked: where along the move the rod met the obstacle, as a fraction of the move (0: where it started,
  /// 1: at the target), and the joints there (paper Fig. 5: the rod sweeps the space between targets). A
  /// driver that only knows the end reports 1 and leaves contact_joints empty.
  double contact_fraction = 1;
  std::optional<JointTarget> contact_joints;

  static MoveResult reached() { return with(MoveStatus::Reached); }
  /// Blocked with the tip at `extension_m`; `fraction` and `joints` say where along the move, when known.
  static MoveResult blocked(double extension_m, double fraction = 1, std::optional<JointTarget> joints = std::nullopt) {
    MoveResult r = with(MoveStatus::Blocked);
    r.blocked_at_extension_m = extension_m;
    r.contact_fraction = fraction;
    r.contact_joints = joints;
    return r;
  }
  static MoveResult fault(std::string why) {
    MoveResult r = with(MoveStatus::Fault);
    r.message = std::move(why);
    return r;
  }

 private:
  static MoveResult with(MoveStatus s) {
    MoveResult r;
    r.status = s;
    return r;
  }
};

/// A driver: `MoveResult move_to(const JointTarget&)`, synchronous, returning when the move ends. The move
/// goes from wherever the last one left the rod; contact anywhere along it ends the move Blocked.
template <class D>
concept AntennaDriver = requires(D& driver, const JointTarget& target) {
  { driver.move_to(target) } -> std::same_as<MoveResult>;
};

}  // namespace feeler
