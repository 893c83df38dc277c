// expect: Similarity<Sim> && [with Sim = SpreadByFunction] && StatesSpreadUse
// expect-clang: 'SpreadByFunction' does not satisfy 'Similarity' && does not satisfy 'UsesSpreadIsBoolConstant'
// uses_spread is a bool constant: a function of that name is refused, not read as "declared nothing" (which
// would mean "reads the spread") nor converted to a pointer that is always true.
#include <feeler/memory/memory.hpp>
struct SpreadByFunction {
  static constexpr const char* name = "spread_by_function";
  static constexpr bool uses_spread() { return false; }
  float similarity(float d, float) const { return d < 1.0f ? 1.0f - d : 0.0f; }
  std::string settings_id() const { return {}; }
};
int main() {
  using M = feeler::Memory<feeler::L1, feeler::BruteForceIndex, SpreadByFunction>;
  M memory(M::Settings{.layout = feeler::DescriptorLayout::plain(1)}, feeler::L1(feeler::DescriptorLayout::plain(1)));
  return static_cast<int>(memory.size());
}
