// An int is not a point cloud: feeler::size must be rejected, naming the PointCloud concept.
#include <feeler/cloud/traits.hpp>
int main() {
  int not_a_cloud = 3;
  return static_cast<int>(feeler::size(not_a_cloud));
}
