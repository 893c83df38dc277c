// The plan executor against a scripted fake antenna and a scripted clock: blocked at step k,
// all reached, fault, timeout; errors never become labels.
#include <doctest/doctest.h>

#include <vector>

#include "feeler/antenna.hpp"
#include "feeler/planner/haptic_planner.hpp"

using namespace feeler;

namespace {
struct FakeClock {
  const double* now;
  double now_s() const { return *now; }
};

/// Answers from a script (Reached past its end) and advances the fake time by each move's duration.
struct FakeAntenna {
  std::vector<MoveStatus> script;
  std::vector<double> durations_s;  // per move; 0.5 s past its end
  double* now;
  std::vector<JointTarget> commands;
  MoveResult move_to(const JointTarget& t) {
    const std::size_t k = commands.size();
    commands.push_back(t);
    *now += k < durations_s.size() ? durations_s[k] : 0.5;
    MoveResult r;
    r.status = k < script.size() ? script[k] : MoveStatus::Reached;
    if (r.status == MoveStatus::Blocked) r.blocked_at_extension_m = t.extension_m * 0.5;
    if (r.status == MoveStatus::Fault) r.message = "encoder lost";
    return r;
  }
};
static_assert(AntennaDriver<FakeAntenna>);

std::vector<JointTarget> targets(int n) {
  std::vector<JointTarget> out;
  for (int i = 0; i < n; ++i) out.push_back({0.1 * i - 0.2, 0.05 * i, 0.4 + 0.1 * i});
  return out;
}

using Executor = PlanExecutor<FakeClock>;
}  // namespace

TEST_CASE("all reached: traversable, full trace with durations") {
  double now = 100;
  FakeAntenna antenna{{}, {1.0, 2.0, 0.25, 0.75}, &now, {}};
  const Executor exec({}, {}, FakeClock{&now});
  const auto plan = targets(4);
  const ProbeResult r = exec.execute(antenna, plan);
  CHECK(r.outcome == ProbeOutcome::Traversable);
  REQUIRE(r.label.has_value());
  CHECK(*r.label == Label::Traversable);
  REQUIRE(r.trace.size() == 4);
  CHECK(r.final_step == kNoStep);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(r.trace[i].kind == ProbeStep::Kind::Target);
    CHECK(r.trace[i].target == i);
    CHECK(r.trace[i].command.extension_m == plan[i].extension_m);
    CHECK(antenna.commands[i].pan_rad == plan[i].pan_rad);
  }
  CHECK(r.trace[1].duration_s == doctest::Approx(2.0));
  CHECK(r.total_s == doctest::Approx(4.0));
}

TEST_CASE("blocked at step k: not traversable, nothing sent after it") {
  for (std::size_t k = 0; k < 5; ++k) {
    CAPTURE(k);
    double now = 0;
    FakeAntenna antenna{std::vector<MoveStatus>(k, MoveStatus::Reached), {}, &now, {}};
    antenna.script.push_back(MoveStatus::Blocked);
    const ProbeResult r = Executor({}, {}, FakeClock{&now}).execute(antenna, targets(5));
    CHECK(r.outcome == ProbeOutcome::NotTraversable);
    REQUIRE(r.label.has_value());
    CHECK(*r.label == Label::NotTraversable);
    CHECK(r.trace.size() == k + 1);
    CHECK(antenna.commands.size() == k + 1);
    CHECK(r.final_step == k);
    CHECK(r.trace.back().result.blocked_at_extension_m == doctest::Approx(targets(5)[k].extension_m * 0.5));
  }
}

TEST_CASE("a fault is an error, never a label") {
  double now = 0;
  FakeAntenna antenna{{MoveStatus::Reached, MoveStatus::Fault}, {}, &now, {}};
  const ProbeResult r = Executor({}, {}, FakeClock{&now}).execute(antenna, targets(4));
  CHECK(r.outcome == ProbeOutcome::Fault);
  CHECK_FALSE(r.labelled());
  CHECK(r.trace.size() == 2);
  CHECK(r.final_step == 1);
  CHECK(r.message.find("encoder lost") != std::string::npos);
}

TEST_CASE("a move longer than move_timeout_s is a timeout, whatever it answered") {
  double now = 0;
  // The slow third move even answers Blocked: a late answer is not evidence.
  FakeAntenna antenna{{MoveStatus::Reached, MoveStatus::Reached, MoveStatus::Blocked}, {1, 1, 7.5}, &now, {}};
  const ProbeResult r = Executor({.move_timeout_s = 5}, {}, FakeClock{&now}).execute(antenna, targets(4));
  CHECK(r.outcome == ProbeOutcome::Timeout);
  CHECK_FALSE(r.labelled());
  REQUIRE(r.trace.size() == 3);
  CHECK(r.trace[2].timed_out);
  CHECK_FALSE(r.trace[1].timed_out);
  CHECK(r.trace[2].duration_s == doctest::Approx(7.5));
  // Exactly at the limit is still in time.
  double t2 = 0;
  FakeAntenna on_time{{}, {5, 5}, &t2, {}};
  CHECK(Executor({.move_timeout_s = 5}, {}, FakeClock{&t2}).execute(on_time, targets(2)).outcome ==
        ProbeOutcome::Traversable);
}

TEST_CASE("a planner's plan: the approach stretches to the furthest range first (Fig. 5)") {
  Cloud<double> object;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) object.emplace_back(-0.2 + 0.1 * i, 0.3 - 0.06 * j, 0.5 + 0.04 * i);
  const Plan<double> plan = HapticPlanner<double>({.score_floor = 0.0}).plan(object, 0.0);
  REQUIRE(plan.targets.size() >= 3);
  double now = 0;
  FakeAntenna antenna{{}, {}, &now, {}};
  const ProbeResult r = Executor({}, {}, FakeClock{&now}).execute(antenna, plan);
  CHECK(r.outcome == ProbeOutcome::Traversable);
  REQUIRE(r.trace.size() == plan.targets.size() + 1);
  CHECK(r.trace[0].kind == ProbeStep::Kind::Approach);
  double furthest = 0;
  for (const auto& t : plan.targets) furthest = std::max(furthest, t.joints.extension_m);
  CHECK(antenna.commands[0].extension_m == furthest);
  CHECK(antenna.commands[0].pan_rad == plan.targets[0].joints.pan_rad);
  for (std::size_t i = 0; i < plan.targets.size(); ++i)
    CHECK(antenna.commands[i + 1].pan_rad == plan.targets[i].joints.pan_rad);
  // Blocked on the approach: the object is not traversable.
  FakeAntenna blocked{{MoveStatus::Blocked}, {}, &now, {}};
  CHECK(Executor({}, {}, FakeClock{&now}).execute(blocked, plan).outcome == ProbeOutcome::NotTraversable);
  // Without the approach, the targets alone.
  FakeAntenna plain{{}, {}, &now, {}};
  CHECK(Executor({.approach_first = false}, {}, FakeClock{&now}).execute(plain, plan).trace.size() ==
        plan.targets.size());
}

TEST_CASE("empty plans and out-of-limit commands move nothing") {
  double now = 0;
  FakeAntenna antenna{{}, {}, &now, {}};
  const Executor exec({}, {}, FakeClock{&now});
  const ProbeResult empty = exec.execute(antenna, std::vector<JointTarget>{});
  CHECK(empty.outcome == ProbeOutcome::NothingToProbe);
  CHECK_FALSE(empty.labelled());
  CHECK(exec.execute(antenna, Plan<float>{}).outcome == ProbeOutcome::NothingToProbe);
  auto bad = targets(3);
  bad[2].extension_m = 1.5;  // beyond the 1 m reach
  CHECK_THROWS_AS(exec.execute(antenna, bad), InvalidArgument);
  CHECK(antenna.commands.empty());
  CHECK_THROWS_AS(Executor({.move_timeout_s = 0}), InvalidArgument);
}

TEST_CASE("the default clock is steady_clock") {
  double unused = 0;
  FakeAntenna antenna{{}, {}, &unused, {}};
  const ProbeResult r = PlanExecutor<>().execute(antenna, targets(2));
  CHECK(r.outcome == ProbeOutcome::Traversable);
  for (const auto& s : r.trace) CHECK(s.duration_s >= 0);
}
