// expect: AntennaDriver && [with D = Fire]
// expect-clang: 'Fire' does not satisfy 'AntennaDriver'
// A driver must say how a move ended (Reached, Blocked or Fault: the haptic cue): one that returns nothing is
// refused.
#include <feeler/antenna/executor.hpp>
struct Fire {
  void move_to(const feeler::JointTarget&) {}
};
int main() {
  Fire driver;
  const feeler::JointTarget t{};
  return feeler::PlanExecutor<>{}.execute(driver, std::span<const feeler::JointTarget>(&t, 1)).label ? 1 : 0;
}
