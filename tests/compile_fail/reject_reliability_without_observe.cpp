// expect: ReliabilityModel && [with Reliability = Forgetful]
// expect-clang: 'Forgetful' does not satisfy 'ReliabilityModel'
// A reliability model must learn from the robot's probes: one without observe(evidence) is refused.
#include "slots.hpp"
struct Forgetful {
  feeler::ReliabilityVerdict judge(const feeler::ContextKey&, const feeler::Recall&) const { return {}; }
};
int main() {
  feeler::Agent<slots::TinyDescriptor, feeler::Memory<>, slots::NoProbePlanner, slots::RefuseExecutor, slots::NeverGate,
                Forgetful>
      agent;
  return static_cast<int>(agent.settings().reach_m);
}
