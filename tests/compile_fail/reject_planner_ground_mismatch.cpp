// expect: ProbePlanner && [with Planner = GroundInDoubles]
// expect-clang: 'GroundInDoubles' does not satisfy 'ProbePlanner' && does not satisfy 'PlansAboveGround'
// A planner that declares takes_ground must offer the ground overload the agent calls: one taking the plane
// in doubles does not match, and is refused rather than silently bypassed for the overload without ground.
#include "slots.hpp"
struct GroundInDoubles {
  static constexpr bool takes_ground = true;
  feeler::Plan<float> plan(const feeler::Cloud<float>&, const feeler::Isometry3<float>&, float) const { return {}; }
  feeler::Plan<float> plan(const feeler::Cloud<float>&, const feeler::Isometry3<float>&,
                           const feeler::GroundPlane<double>&, float) const {
    return {};
  }
};
int main() {
  feeler::Agent<slots::TinyDescriptor, feeler::Memory<>, GroundInDoubles> agent;
  return static_cast<int>(agent.settings().reach_m);
}
