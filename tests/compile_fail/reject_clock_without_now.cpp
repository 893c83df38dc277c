// expect: ProbeClock && [with C = Ticks]
// expect-clang: 'Ticks' does not satisfy 'ProbeClock'
// The executor times every move in seconds (a late answer is a Timeout): a clock without now_s() is refused.
#include <feeler/antenna/executor.hpp>
struct Ticks {
  long ticks() const { return 0; }
};
int main() {
  feeler::PlanExecutor<Ticks> executor;
  return executor.settings().approach_first ? 0 : 1;
}
