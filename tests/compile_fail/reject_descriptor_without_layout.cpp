// expect: Descriptor && [with D = Unlaid]
// expect-clang: 'Unlaid' does not satisfy 'Descriptor'
// A descriptor must state its layout (dimension and blocks): without it no memory can hold its values.
#include <span>

#include "feeler/descriptor/descriptor.hpp"
struct Unlaid {
  template <feeler::PointCloud C>
  void describe(const C&, std::span<float> out) const {
    out[0] = 0;
  }
};
int main() { return static_cast<int>(feeler::describe(Unlaid{}, feeler::Cloud<float>{}).size()); }
