// The robot's own antenna driver. feeler asks one thing of it: `MoveResult move_to(const JointTarget&)`,
// returning when the move ends. A real one sends the joints to the servos and reads the contact switch;
// this stand-in has a firm object `contact_at_m` from the joint, so any move that extends the rod
// further ends blocked there.
#pragma once

#include <feeler/antenna/driver.hpp>

namespace robot {

class RodDriver {
 public:
  explicit RodDriver(double contact_at_m) : contact_at_m_(contact_at_m) {}

  feeler::MoveResult move_to(const feeler::JointTarget& target) {
    ++moves_;
    if (target.extension_m > contact_at_m_) return feeler::MoveResult::blocked(contact_at_m_);
    return feeler::MoveResult::reached();
  }
  int moves() const { return moves_; }

 private:
  double contact_at_m_;
  int moves_ = 0;
};

}  // namespace robot
