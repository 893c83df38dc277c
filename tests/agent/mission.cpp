// The mission runner (paper Fig. 3, II.G): its loop against scripted fakes, then a simulated robot that
// drives through a shrub patch, turns back at a rock, gets stuck in flimsy canes and stops for a wall.
#include <doctest/doctest.h>

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "feeler/agent.hpp"

using namespace feeler;

namespace {

// A base whose measured progress follows a script (then repeats its last value).
struct FakeBase {
  std::deque<double> measured;
  double last = 0.05;
  std::vector<double> commands;
  int stops = 0;
  BaseMotion drive(double d) {
    commands.push_back(d);
    if (!measured.empty()) last = measured.front(), measured.pop_front();
    return {d, last};
  }
  void stop() { ++stops; }
};
static_assert(RobotBase<FakeBase>);

struct FakeCamera {
  int frames = 0;
  Cloud<float> capture() {
    ++frames;
    return Cloud<float>{};
  }
};
static_assert(FrameSource<FakeCamera>);

struct FakeAntenna {
  MoveResult move_to(const JointTarget&) { return MoveResult::reached(); }
};

// An agent that answers from scripts: the labels of its assessments and, per step, whether the gate opens.
struct ScriptedAgent {
  std::deque<Label> labels;
  std::deque<bool> gate;
  std::vector<std::string> calls;
  Decision<float> answer(const char* what) {
    calls.push_back(what);
    Decision<float> d;
    d.label = labels.empty() ? Label::Traversable : labels.front();
    if (!labels.empty()) labels.pop_front();
    d.action = d.label == Label::Unknown ? Action::Undecided : Action::Probed;
    d.gist.value = double(calls.size());
    return d;
  }
  template <class F, class D>
  Decision<float> assess(const F&, D&, double) {
    return answer("assess");
  }
  template <class D>
  Decision<float> reassess(D&, double) {
    return answer("reassess");
  }
  void begin_traversal(const Gist& g, double) { calls.push_back("begin " + std::to_string(int(g.value))); }
  template <class F>
  TraverseStep traverse_step(const F&, double) {
    calls.push_back("step");
    TraverseStep s;
    s.reassess = !gate.empty() && gate.front();
    if (!gate.empty()) gate.pop_front();
    return s;
  }
  StuckReport stuck(double) {
    calls.push_back("stuck");
    return {RecordId{7}, std::nullopt};
  }
};

struct ZeroClock {
  double now_s() const { return 0; }
};

using Runner = MissionRunner<ZeroClock>;

}  // namespace

TEST_CASE("mission: traversable, free driving: drives goal_m in step_m steps, one frame per step") {
  ScriptedAgent agent;
  FakeBase base;
  FakeCamera camera;
  FakeAntenna antenna;
  const MissionReport r = Runner({.step_m = 0.05, .goal_m = 0.48}).run(agent, base, camera, antenna);
  CHECK(r.outcome == MissionOutcome::Completed);
  CHECK(r.steps == 10);
  CHECK(r.measured_m == doctest::Approx(0.5));  // ten steps: nine make 0.45
  CHECK(base.commands == std::vector<double>(10, 0.05));
  CHECK(camera.frames == 11);  // the assessment's and one per step
  CHECK(r.assessments == 1);
  CHECK(r.trace.size() == 11);
  CHECK(r.trace.front().kind == MissionEvent::Kind::Assess);
  CHECK(base.stops == 1);
  CHECK(agent.calls[1] == "begin 1");
}

TEST_CASE("mission: not traversable at once: turns back without moving") {
  ScriptedAgent agent;
  agent.labels = {Label::NotTraversable};
  FakeBase base;
  FakeCamera camera;
  FakeAntenna antenna;
  const MissionReport r = Runner().run(agent, base, camera, antenna);
  CHECK(r.outcome == MissionOutcome::TurnedBack);
  CHECK(base.commands.empty());
  CHECK(r.trace.size() == 1);
}

TEST_CASE("mission: an open gate stops the robot for a new verification; its label decides") {
  SUBCASE("still traversable: the gate restarts from the new assessment's gist and the robot goes on") {
    ScriptedAgent agent;
    agent.gate = {false, true, false, false};
    FakeBase base;
    FakeCamera camera;
    FakeAntenna antenna;
    const MissionReport r = Runner({.step_m = 0.05, .goal_m = 0.24}).run(agent, base, camera, antenna);
    CHECK(r.outcome == MissionOutcome::Completed);
    CHECK(r.assessments == 2);
    const std::vector<std::string> expected = {"assess",  "begin 1", "step", "step", "reassess",
                                               "begin 5", "step",    "step", "step"};
    CHECK(agent.calls == expected);
    CHECK(r.trace[3].kind == MissionEvent::Kind::Reassess);
    CHECK(base.stops == 2);  // for the verification, and at the end
  }
  SUBCASE("not traversable any more (a wall behind the bush): turns back") {
    ScriptedAgent agent;
    agent.labels = {Label::Traversable, Label::NotTraversable};
    agent.gate = {false, false, true};
    FakeBase base;
    FakeCamera camera;
    FakeAntenna antenna;
    const MissionReport r = Runner().run(agent, base, camera, antenna);
    CHECK(r.outcome == MissionOutcome::TurnedBack);
    CHECK(r.steps == 3);
  }
  SUBCASE("a probe with no label stops the robot: undecided") {
    ScriptedAgent agent;
    agent.labels = {Label::Traversable, Label::Unknown};
    agent.gate = {true};
    FakeBase base;
    FakeCamera camera;
    FakeAntenna antenna;
    CHECK(Runner().run(agent, base, camera, antenna).outcome == MissionOutcome::Undecided);
  }
  SUBCASE("a gate that keeps opening ends at max_reassessments") {
    ScriptedAgent agent;
    agent.gate = std::deque<bool>(100, true);
    FakeBase base;
    FakeCamera camera;
    FakeAntenna antenna;
    const MissionReport r = Runner({.max_reassessments = 3}).run(agent, base, camera, antenna);
    CHECK(r.outcome == MissionOutcome::GaveUp);
    CHECK(r.assessments == 4);
  }
}

TEST_CASE("mission: no measured progress: stuck after the window, the object relabelled, the robot stopped") {
  ScriptedAgent agent;
  FakeBase base;
  base.measured = {0.05, 0.05, 0.0};  // then 0 for ever: the wheels spin in the canes
  FakeCamera camera;
  FakeAntenna antenna;
  const MissionReport r = Runner().run(agent, base, camera, antenna);
  CHECK(r.outcome == MissionOutcome::Stuck);
  CHECK(r.steps == 5);  // two free steps, then three without progress fill the 0.15 m window
  CHECK(r.trace.back().kind == MissionEvent::Kind::Stuck);
  CHECK(r.trace.back().relabel.relabelled == RecordId{7});
  CHECK(agent.calls.back() == "stuck");
  CHECK(camera.frames == 5);  // no frame is read for the stuck step
}

TEST_CASE("mission: slow progress that never sticks ends at max_steps, and the settings are checked") {
  ScriptedAgent agent;
  FakeBase base;
  base.last = 0.02;  // 40% of each command
  FakeCamera camera;
  FakeAntenna antenna;
  const MissionReport r = Runner({.goal_m = 10, .max_steps = 30}).run(agent, base, camera, antenna);
  CHECK(r.outcome == MissionOutcome::GaveUp);
  CHECK(r.steps == 30);
  CHECK_THROWS_AS(Runner({.step_m = 0}), InvalidArgument);
  CHECK_THROWS_AS(Runner({.goal_m = NAN}), InvalidArgument);
  CHECK_THROWS_AS(Runner({.stuck = {.window_m = -1}}), InvalidArgument);
}

TEST_CASE("mission: the trace as CSV has a header and one line per event, reasons quoted") {
  ScriptedAgent agent;
  agent.labels = {Label::NotTraversable};
  FakeBase base;
  FakeCamera camera;
  FakeAntenna antenna;
  MissionReport r = Runner().run(agent, base, camera, antenna);
  r.trace.front().reason = "said \"no\", twice";
  const std::string csv = trace_csv(r);
  CHECK(csv.rfind("kind,time_s,step,", 0) == 0);
  CHECK(csv.find("\nassess,0.000,0,") != std::string::npos);
  CHECK(csv.find(",\"said \"\"no\"\", twice\"\n") != std::string::npos);
}
