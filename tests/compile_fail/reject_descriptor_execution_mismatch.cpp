// expect: Descriptor && [with D = ThreadsOnly]
// expect-clang: 'ThreadsOnly' does not satisfy 'Descriptor'
// A descriptor that declares takes_execution must describe under every policy the agent may pass: one whose
// overload takes Threads alone (not Sequential, the default) is refused.
#include <span>

#include "feeler/descriptor/descriptor.hpp"
struct ThreadsOnly {
  static constexpr bool takes_execution = true;
  feeler::DescriptorLayout layout_ = feeler::DescriptorLayout::plain(1);
  const feeler::DescriptorLayout& layout() const { return layout_; }
  template <feeler::PointCloud C>
  void describe(const C&, std::span<float> out) const {
    out[0] = 0;
  }
  template <feeler::PointCloud C>
  void describe(const C&, std::span<float> out, const feeler::Threads&) const {
    out[0] = 0;
  }
};
int main() { return static_cast<int>(feeler::describe(ThreadsOnly{}, feeler::Cloud<float>{}).size()); }
