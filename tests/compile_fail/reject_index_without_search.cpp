// expect: MemoryIndex
// A memory index must search into a caller's span (MemoryIndex): one that only syncs is refused.
#include <feeler/memory/memory.hpp>
template <class M>
struct SyncOnly {
  static constexpr const char* name = "sync_only";
  struct Settings {};
  SyncOnly(const feeler::RecordStore&, const M&, const Settings&) {}
  void sync() {}
};
int main() {
  feeler::Memory<feeler::L1, SyncOnly> memory(feeler::DescriptorLayout::plain(4));
  return static_cast<int>(memory.size());
}
