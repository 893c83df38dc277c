// expect: RobotBase<B> && [with B = Wheels] && b.stop()
// expect-clang: 'Wheels' does not satisfy 'RobotBase' && no member named 'stop'
// The mission runner drives a RobotBase: a base that cannot be stopped is refused.
#include <feeler/agent.hpp>
struct Wheels {
  feeler::BaseMotion drive(double d) { return {d, d}; }
};
struct Camera {
  feeler::Cloud<float> capture() { return {}; }
};
struct Still {
  feeler::MoveResult move_to(const feeler::JointTarget&) { return feeler::MoveResult::reached(); }
};
int main() {
  feeler::Agent<> agent;
  Wheels base;
  Camera camera;
  Still antenna;
  return feeler::MissionRunner<>().run(agent, base, camera, antenna).steps == 0 ? 0 : 1;
}
