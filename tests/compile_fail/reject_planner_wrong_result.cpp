// expect: ProbePlanner && [with Planner = PointsOnly]
// expect-clang: 'PointsOnly' does not satisfy 'ProbePlanner'
// A planner must return a Plan<float> the executor can run: a list of points is refused.
#include "slots.hpp"
struct PointsOnly {
  feeler::Cloud<float> plan(const feeler::Cloud<float>& object, const feeler::Isometry3<float>&, float) const {
    return object;
  }
};
int main() {
  feeler::Agent<slots::TinyDescriptor, feeler::Memory<>, PointsOnly> agent;
  return static_cast<int>(agent.settings().reach_m);
}
