// expect: ProbePlanner && [with Planner = PolicyWithoutGround]
// expect-clang: 'PolicyWithoutGround' does not satisfy 'ProbePlanner'
// A planner that declares takes_execution must offer the policy overload the agent calls: with takes_ground,
// the ground and then the policy. One that left the ground out is refused, not run on one thread unnoticed.
#include "slots.hpp"
struct PolicyWithoutGround {
  static constexpr bool takes_ground = true;
  static constexpr bool takes_execution = true;
  feeler::Plan<float> plan(const feeler::Cloud<float>&, const feeler::Isometry3<float>&,
                           const feeler::GroundPlane<float>&, float) const {
    return {};
  }
  template <feeler::ExecutionPolicy E>
  feeler::Plan<float> plan(const feeler::Cloud<float>&, const feeler::Isometry3<float>&, float, const E&) const {
    return {};
  }
};
int main() {
  feeler::Agent<slots::TinyDescriptor, feeler::Memory<>, PolicyWithoutGround> agent;
  return static_cast<int>(agent.settings().reach_m);
}
