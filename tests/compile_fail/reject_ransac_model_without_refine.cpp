// expect: RansacModel && [with M = NoRefit]
// expect-clang: 'NoRefit' does not satisfy 'RansacModel'
// RANSAC refits the best model on its inliers (RansacModel::refine): a model without that step is refused.
#include <feeler/geometry/ransac.hpp>
struct NoRefit {
  using Params = float;
  static constexpr std::size_t sample_size = 1;
  std::size_t size() const { return 1; }
  std::optional<float> fit(std::span<const std::uint32_t>) const { return 0.0f; }
  double distance(const float&, std::size_t) const { return 0; }
};
int main() { return feeler::Ransac{}.run(NoRefit{}, 1).inliers.empty() ? 0 : 1; }
