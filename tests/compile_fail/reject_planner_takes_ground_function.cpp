// expect: ProbePlanner && [with Planner = GroundByFunction]
// expect-clang: 'GroundByFunction' does not satisfy 'ProbePlanner'
// takes_ground is a bool constant: a function of that name is refused, not read as "declared nothing".
#include "slots.hpp"
struct GroundByFunction {
  static constexpr bool takes_ground() { return true; }
  feeler::Plan<float> plan(const feeler::Cloud<float>&, const feeler::Isometry3<float>&,
                           const feeler::GroundPlane<float>&, float) const {
    return {};
  }
};
int main() {
  feeler::Agent<slots::TinyDescriptor, feeler::Memory<>, GroundByFunction> agent;
  return static_cast<int>(agent.settings().reach_m);
}
