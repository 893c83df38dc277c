// expect: invalid use of member function && memory() const
// expect-clang: reference to non-static member function must be called
// The agent's memory is private: assigning another memory (here of another layout) after the constructor
// checked the layout is refused. Build another agent instead.
#include "slots.hpp"
int main() {
  using namespace slots;
  Agent<TinyDescriptor, Memory<>, NoProbePlanner> agent;
  agent.memory = Memory<>(DescriptorLayout::plain(2));
  return 0;
}
