// expect: JointPlan && [with P = Waypoints]
// expect-clang: 'Waypoints' does not satisfy 'JointPlan'
// The executor moves the antenna to joint targets: a plan of Cartesian points without joints is refused.
#include <feeler/antenna/executor.hpp>
#include <optional>
#include <vector>
struct Waypoints {
  std::optional<feeler::JointTarget> approach;
  std::vector<Eigen::Vector3f> targets;
};
struct Still {
  feeler::MoveResult move_to(const feeler::JointTarget&) { return feeler::MoveResult::reached(); }
};
int main() {
  Still driver;
  return feeler::PlanExecutor<>{}.execute(driver, Waypoints{}).labelled() ? 1 : 0;
}
