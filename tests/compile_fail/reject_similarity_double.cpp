// expect: Similarity && [with S = DoubleKernel]
// expect-clang: 'DoubleKernel' does not satisfy 'Similarity'
// A similarity maps (distance, spread) floats to a float the recall sums: one of another signature is refused.
#include <feeler/memory/memory.hpp>
struct DoubleKernel {
  static constexpr const char* name = "double_kernel";
  double similarity(double d) const { return 1.0 / (1.0 + d); }
  std::string settings_id() const { return {}; }
};
int main() {
  using M = feeler::Memory<feeler::L1, feeler::BruteForceIndex, DoubleKernel>;
  M memory(M::Settings{.layout = feeler::DescriptorLayout::plain(1)}, feeler::L1(feeler::DescriptorLayout::plain(1)));
  return static_cast<int>(memory.size());
}
