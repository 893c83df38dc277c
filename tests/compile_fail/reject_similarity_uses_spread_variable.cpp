// expect: Similarity<Sim> && [with Sim = SpreadByVariable] && StatesSpreadUse
// expect-clang: 'SpreadByVariable' does not satisfy 'Similarity' && does not satisfy 'UsesSpreadIsBoolConstant'
// uses_spread is a compile-time constant: a static variable that could change at run time is refused.
#include <feeler/memory/memory.hpp>
struct SpreadByVariable {
  static constexpr const char* name = "spread_by_variable";
  static inline bool uses_spread = false;
  float similarity(float d, float) const { return d < 1.0f ? 1.0f - d : 0.0f; }
  std::string settings_id() const { return {}; }
};
int main() {
  using M = feeler::Memory<feeler::L1, feeler::BruteForceIndex, SpreadByVariable>;
  M memory(M::Settings{.layout = feeler::DescriptorLayout::plain(1)}, feeler::L1(feeler::DescriptorLayout::plain(1)));
  return static_cast<int>(memory.size());
}
