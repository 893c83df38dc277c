// expect: ReliabilityModel && [with R = Forgetful]
// expect-clang: 'Forgetful' does not satisfy 'ReliabilityModel'
// A reliability model must learn from the robot's probes: one without observe(evidence) is refused.
#include "feeler/reliability/acting_rule.hpp"
struct Forgetful {
  feeler::ReliabilityVerdict judge(const feeler::ContextKey&, const feeler::Recall&) const { return {}; }
};
int main() {
  const Forgetful model;
  return static_cast<int>(feeler::ask_reliability(model, feeler::ContextKey{}, feeler::Recall{}, 0.5).act());
}
