// expect: ProbeExecutor && [with Executor = Driverless
// expect-clang: 'ProbeExecutor<Driverless, slots::StillDriver>' evaluated to false
// An executor runs a plan on the driver the caller passes to assess(): one that takes no driver is refused.
#include "slots.hpp"
struct Driverless {
  feeler::ProbeResult execute(const feeler::Plan<float>&) const { return {}; }
};
int main() {
  feeler::Agent<slots::TinyDescriptor, feeler::Memory<>, slots::NoProbePlanner, Driverless> agent;
  slots::StillDriver driver;
  return agent.assess(feeler::Cloud<float>{}, driver).probe ? 1 : 0;
}
