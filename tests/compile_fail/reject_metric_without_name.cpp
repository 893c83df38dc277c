// expect: Metric && [with M = Unnamed]
// expect-clang: 'Unnamed' does not satisfy 'Metric'
// A metric's name goes into the journal header (a memory file says how its distances were taken): a metric
// without one is refused.
#include <feeler/memory/memory.hpp>
struct Unnamed {
  float distance(const float* a, const float* b, std::size_t) const { return a[0] > b[0] ? a[0] - b[0] : b[0] - a[0]; }
};
int main() {
  feeler::Memory<Unnamed> memory(feeler::Memory<Unnamed>::Settings{.layout = feeler::DescriptorLayout::plain(1)},
                                 Unnamed{});
  return static_cast<int>(memory.size());
}
