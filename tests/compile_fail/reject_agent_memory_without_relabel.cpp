// expect: AgentMemory && [with MemoryT = AppendOnly]
// expect-clang: 'AppendOnly' does not satisfy 'AgentMemory'
// The agent relabels the record of an object it got stuck in (paper II.G): a memory without relabel is refused.
#include "slots.hpp"
struct AppendOnly {
  feeler::Memory<> inner{feeler::DescriptorLayout::plain(1)};
  const feeler::DescriptorLayout& layout() const { return inner.layout(); }
  feeler::Recall recall(std::span<const float> d) const { return inner.recall(d); }
  feeler::AddResult add(std::span<const float> d, feeler::Label l, double t, feeler::Source s) {
    return inner.add(d, l, t, s);
  }
};
int main() {
  feeler::Agent<slots::TinyDescriptor, AppendOnly> agent;
  return static_cast<int>(agent.settings().reach_m);
}
