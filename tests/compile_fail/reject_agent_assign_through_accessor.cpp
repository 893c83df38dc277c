// expect: discards qualifiers && const feeler::Memory<>
// expect-clang: no viable overloaded '=' && 'this' argument has type 'const feeler::Memory<>'
// The memory accessor is read-only: a memory of another layout cannot be assigned through it either.
#include "slots.hpp"
int main() {
  using namespace slots;
  Agent<TinyDescriptor, Memory<>, NoProbePlanner> agent;
  agent.memory() = Memory<>(DescriptorLayout::plain(2));
  return 0;
}
