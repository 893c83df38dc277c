// The positive control of the slot cases: every slot filled by a minimal model of its concept compiles.
#include "slots.hpp"
int main() {
  using namespace slots;
  Agent<TinyDescriptor, Memory<>, NoProbePlanner, RefuseExecutor, NeverGate> agent;
  StillDriver driver;
  const Cloud<float> frame;
  return agent.assess(frame, driver).probe ? 1 : 0;
}
