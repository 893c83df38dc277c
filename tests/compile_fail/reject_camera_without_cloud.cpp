// expect: FrameSource<F> && [with F = DepthImage] && s.capture()
// expect-clang: 'DepthImage' does not satisfy 'FrameSource' && 'std::vector<float>' does not satisfy 'FloatCloud'
// The mission runner reads point clouds from its camera (FrameSource): a camera returning a raw depth image is
// refused.
#include <feeler/agent.hpp>
#include <vector>
struct Wheels {
  feeler::BaseMotion drive(double d) { return {d, d}; }
  void stop() {}
};
struct DepthImage {
  std::vector<float> capture() { return {}; }
};
struct Still {
  feeler::MoveResult move_to(const feeler::JointTarget&) { return feeler::MoveResult::reached(); }
};
int main() {
  feeler::Agent<> agent;
  Wheels base;
  DepthImage camera;
  Still antenna;
  return feeler::MissionRunner<>().run(agent, base, camera, antenna).steps == 0 ? 0 : 1;
}
