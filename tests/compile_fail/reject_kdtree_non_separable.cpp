// expect: SeparableMetric
// A metric with only a distance (no per-dimension terms) cannot drive a kd-tree: rejected at compile time.
#include <feeler/memory/kdtree_index.hpp>
#include <feeler/memory/memory.hpp>
struct MaxAbs {  // L-infinity: a Metric, but not separable as a sum
  static constexpr const char* name = "max_abs";
  float distance(const float* a, const float* b, std::size_t dim) const {
    float m = 0.0f;
    for (std::size_t i = 0; i < dim; ++i) m = a[i] - b[i] > m ? a[i] - b[i] : (b[i] - a[i] > m ? b[i] - a[i] : m);
    return m;
  }
};
int main() {
  feeler::Memory<MaxAbs, feeler::KdTreeIndex> memory(
      feeler::Memory<MaxAbs, feeler::KdTreeIndex>::Settings{.layout = feeler::DescriptorLayout::plain(8)}, MaxAbs{});
  return static_cast<int>(memory.size());
}
