// expect: GridWindow && [with W = Anonymous]
// expect-clang: 'Anonymous' does not satisfy 'GridWindow'
// A descriptor window is named in the descriptor's layout id (memories never mix two windows): one without
// id() is refused.
#include <feeler/descriptor/line_histogram.hpp>
struct Anonymous {
  static constexpr bool needs_point_bounds = true;
  void validate() const {}
  feeler::XyRect rect(const feeler::XyRect& bounds) const { return bounds; }
};
int main() {
  feeler::LineHistogram<16, 14, Anonymous> histogram;
  return static_cast<int>(histogram.layout().dimension);
}
