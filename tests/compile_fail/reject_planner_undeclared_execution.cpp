// expect: ProbePlanner && [with Planner = SilentPolicy]
// expect-clang: 'SilentPolicy' does not satisfy 'ProbePlanner'
// A planner with a policy overload that does not say whether the agent should call it is refused: declare
// takes_execution = true (the agent passes its policy) or false (the agent calls the overload without it).
#include "slots.hpp"
struct SilentPolicy {
  feeler::Plan<float> plan(const feeler::Cloud<float>&, const feeler::Isometry3<float>&, float) const { return {}; }
  template <feeler::ExecutionPolicy E>
  feeler::Plan<float> plan(const feeler::Cloud<float>&, const feeler::Isometry3<float>&, float, const E&) const {
    return {};
  }
};
int main() {
  feeler::Agent<slots::TinyDescriptor, feeler::Memory<>, SilentPolicy> agent;
  return static_cast<int>(agent.settings().reach_m);
}
