// expect: ProbePlanner && [with Planner = SilentGround]
// expect-clang: 'SilentGround' does not satisfy 'ProbePlanner'
// A planner with a ground overload that does not say whether the agent should call it is refused: declare
// takes_ground = true (the agent passes its ground) or false (the agent calls the overload without ground).
#include "slots.hpp"
struct SilentGround {
  feeler::Plan<float> plan(const feeler::Cloud<float>&, const feeler::Isometry3<float>&, float) const { return {}; }
  feeler::Plan<float> plan(const feeler::Cloud<float>&, const feeler::Isometry3<float>&,
                           const feeler::GroundPlane<float>&, float) const {
    return {};
  }
};
int main() {
  feeler::Agent<slots::TinyDescriptor, feeler::Memory<>, SilentGround> agent;
  return static_cast<int>(agent.settings().reach_m);
}
