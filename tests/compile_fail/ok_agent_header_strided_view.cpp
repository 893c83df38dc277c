// feeler/agent.hpp alone is enough to assess a raw sensor buffer: StridedView is the documented way in.
#include <feeler/agent.hpp>

struct Rod {
  feeler::MoveResult move_to(const feeler::JointTarget&) { return feeler::MoveResult::reached(); }
};

int main() {
  const float xyzi[8] = {0, 0, 1, 7, 0.1f, 0, 1, 7};  // a LiDAR's x, y, z, intensity
  const feeler::StridedView<float> frame(xyzi, 2, 4 * sizeof(float));
  feeler::Agent<> agent;
  Rod rod;
  return agent.assess(frame, rod).voxels > 0;
}
