// expect: TraversalGate && [with Gate = Forgetful]
// expect-clang: 'Forgetful' does not satisfy 'TraversalGate'
// The agent reports how far the gist moved from the gate's reference: a gate without reference() is refused.
#include "slots.hpp"
struct Forgetful {
  void start(const feeler::Gist&, double) {}
  bool update(const feeler::Gist&, double) { return true; }
};
int main() {
  feeler::Agent<slots::TinyDescriptor, feeler::Memory<>, slots::NoProbePlanner, slots::RefuseExecutor, Forgetful> agent;
  return static_cast<int>(agent.settings().reach_m);
}
