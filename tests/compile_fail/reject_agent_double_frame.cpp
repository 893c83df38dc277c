// expect: FloatCloud && [with C = std::vector<Eigen::Matrix<double
// expect-clang: 'std::vector<Eigen::Matrix<double, 3, 1, 0>>' does not satisfy 'FloatCloud'
// The agent's frames are float, as sensors deliver them (one voxel table, no silent conversion per frame):
// a double frame is refused; convert it once where it is made.
#include "slots.hpp"
int main() {
  feeler::Agent<slots::TinyDescriptor> agent;
  return static_cast<int>(agent.perceive(feeler::Cloud<double>{}).centroids.size());
}
