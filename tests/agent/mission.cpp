// The mission runner (paper Fig. 3, II.G): its loop against scripted fakes, then a simulated robot that
// drives through a shrub patch, turns back at a rock, gets stuck in flimsy canes and stops for a wall.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "feeler/agent.hpp"

using namespace feeler;

namespace {

// A base whose measured progress follows a script (then repeats its last value), or with `exact` the command.
struct FakeBase {
  std::deque<double> measured;
  double last = 0.05;
  bool exact = false;
  std::vector<double> commands;
  int stops = 0;
  BaseMotion drive(double d) {
    commands.push_back(d);
    if (exact) return {d, d};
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

// An agent that answers from scripts: the labels of its assessments, how far ahead their object begins (0 when
// not scripted: the robot is at it) and, per step, whether the gate opens.
struct ScriptedAgent {
  std::deque<Label> labels;
  std::deque<float> nearest;
  std::deque<bool> gate;
  std::vector<std::string> calls;
  Decision<float> answer(const char* what) {
    calls.push_back(what);
    Decision<float> d;
    d.label = labels.empty() ? Label::Traversable : labels.front();
    if (!labels.empty()) labels.pop_front();
    if (!nearest.empty()) d.nearest_m = nearest.front(), nearest.pop_front();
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
  Gist begin_traversal(const F&, double) {
    calls.push_back("begin at frame");
    return Gist{0.5, 1, 2, {}};
  }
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

std::vector<MissionEvent::Kind> kinds(const MissionReport& r) {
  std::vector<MissionEvent::Kind> out;
  for (const MissionEvent& e : r.trace) out.push_back(e.kind);
  return out;
}

TEST_CASE("nearest_ahead: where the object begins, along the camera axis laid flat on the ground") {
  const Cloud<float> object = {{0.3f, 0.1f, 0.9f}, {-0.2f, 0.0f, 0.7f}, {0.0f, 0.2f, 1.1f}};
  CHECK(nearest_ahead(object, GroundPlane<float>::level(0.3f)) == 0.7f);
  // A camera pitched down by 30 degrees: the ground's up leans toward -z in its frame, and "ahead" is the axis
  // without that component: for the point straight down the axis at 1 m, cos(30 deg) of it.
  const float c = std::cos(0.5236f), s = std::sin(0.5236f);
  const GroundPlane<float> pitched{Point3<float>(0, -c, -s), 0.3f};
  CHECK(nearest_ahead(Cloud<float>{{0, 0, 1}}, pitched) == doctest::Approx(c).epsilon(1e-5));
  CHECK(nearest_ahead(Cloud<float>{}, GroundPlane<float>::level(0.3f)) == 0.0f);
  CHECK(nearest_ahead(object, GroundPlane<float>{Point3<float>(0, 0, 1), 0}) == 0.0f);  // no forward direction
}

TEST_CASE("mission: the reference gist is taken at the object's near side, not where the robot assessed") {
  using K = MissionEvent::Kind;
  SUBCASE("the robot drives up to the object without a gate, reads a frame there and starts the gate from it") {
    ScriptedAgent agent;
    agent.nearest = {0.22f, 0.4f};  // the reassessment's object also starts ahead: it is not approached
    agent.gate = {false, true, false, false};
    FakeBase base;
    base.exact = true;
    FakeCamera camera;
    FakeAntenna antenna;
    const MissionReport r = Runner({.step_m = 0.05, .goal_m = 0.39}).run(agent, base, camera, antenna);
    CHECK(r.outcome == MissionOutcome::Completed);
    const std::vector<double> expected_commands = {0.05, 0.05, 0.05, 0.05, 0.02, 0.05, 0.05, 0.05, 0.05};
    REQUIRE(base.commands.size() == expected_commands.size());
    for (std::size_t i = 0; i < expected_commands.size(); ++i)
      CHECK(base.commands[i] == doctest::Approx(expected_commands[i]));
    const std::vector<std::string> expected_calls = {"assess",   "begin at frame", "step", "step",
                                                     "reassess", "begin 5",        "step", "step"};
    CHECK(agent.calls == expected_calls);
    const std::vector<K> expected_kinds = {K::Assess,   K::Approach, K::Approach,  K::Approach,
                                           K::Approach, K::Approach, K::Reference, K::Step,
                                           K::Step,     K::Reassess, K::Step,      K::Step};
    CHECK(kinds(r) == expected_kinds);
    CHECK(r.trace[6].measured_m == doctest::Approx(0.22));
    CHECK(r.trace[6].traverse.gist.value == 0.5);  // the frame read at the near side
    CHECK(camera.frames == 1 + 1 + 4);             // the assessment's, the reference's, one per traversal step
    CHECK(r.steps == 9);
  }
  SUBCASE("a camera behind the front face: the approach is shorter by that distance") {
    ScriptedAgent agent;
    agent.nearest = {0.22f};
    FakeBase base;
    base.exact = true;
    FakeCamera camera;
    FakeAntenna antenna;
    Runner({.step_m = 0.05, .goal_m = 0.2, .camera_behind_front_m = 0.1}).run(agent, base, camera, antenna);
    REQUIRE(base.commands.size() >= 3);
    CHECK(base.commands[2] == doctest::Approx(0.02));
    CHECK(agent.calls[1] == "begin at frame");
  }
  SUBCASE("approach_first = false: the gate starts from the assessment's frame, as before") {
    ScriptedAgent agent;
    agent.nearest = {0.22f};
    FakeBase base;
    base.exact = true;
    FakeCamera camera;
    FakeAntenna antenna;
    const MissionReport r =
        Runner({.step_m = 0.05, .goal_m = 0.14, .approach_first = false}).run(agent, base, camera, antenna);
    CHECK(agent.calls[1] == "begin 1");
    CHECK(base.commands == std::vector<double>(3, 0.05));
    CHECK(kinds(r) == std::vector<K>{K::Assess, K::Step, K::Step, K::Step});
  }
  SUBCASE("stuck on the way to the object: the stuck detector runs during the approach") {
    ScriptedAgent agent;
    agent.nearest = {0.6f};
    FakeBase base;
    base.measured = {0.05, 0.0};  // then 0 for ever
    FakeCamera camera;
    FakeAntenna antenna;
    const MissionReport r = Runner().run(agent, base, camera, antenna);
    CHECK(r.outcome == MissionOutcome::Stuck);
    CHECK(r.trace.back().kind == K::Stuck);
    CHECK(agent.calls.back() == "stuck");
    CHECK(camera.frames == 1);  // no gate ran: only the assessment's frame was read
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
