// Positive control: the same non-separable metric is fine with the brute-force index.
#include <feeler/memory/memory.hpp>
struct MaxAbs {
  static constexpr const char* name = "max_abs";
  float distance(const float* a, const float* b, std::size_t dim) const {
    float m = 0.0f;
    for (std::size_t i = 0; i < dim; ++i) m = a[i] - b[i] > m ? a[i] - b[i] : (b[i] - a[i] > m ? b[i] - a[i] : m);
    return m;
  }
};
int main() {
  feeler::Memory<MaxAbs> memory(feeler::Memory<MaxAbs>::Settings{.layout = feeler::DescriptorLayout::plain(8)},
                                MaxAbs{});
  return static_cast<int>(memory.size());
}
