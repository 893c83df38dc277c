// The positive control of the slot cases: every slot filled by a minimal model of its concept compiles.
#include "slots.hpp"
int main() {
  using namespace slots;
  Agent<TinyDescriptor, Memory<>, NoProbePlanner, RefuseExecutor, NeverGate, TrustNothing> agent;
  StillDriver driver;
  const Cloud<float> frame;
  // The slots are read through const accessors.
  return agent.assess(frame, driver).probe || agent.memory().layout().dimension != 1 ? 1 : 0;
}
