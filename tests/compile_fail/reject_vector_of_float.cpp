// A flat std::vector<float> has no x, y, z structure: rejected, naming the PointCloud concept.
#include <feeler/cloud/traits.hpp>
#include <vector>
int main() {
  std::vector<float> flat(9, 0.0f);
  return static_cast<int>(feeler::point(flat, 0).x());
}
