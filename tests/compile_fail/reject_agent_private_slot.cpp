// expect: memory_ && is private within this context
// expect-clang: 'memory_' is a private member of
// The slots themselves are private members: neither the memory nor the descriptor can be replaced by name.
#include "slots.hpp"
int main() {
  using namespace slots;
  Agent<TinyDescriptor, Memory<>, NoProbePlanner> agent;
  agent.memory_ = Memory<>(DescriptorLayout::plain(2));
  return 0;
}
