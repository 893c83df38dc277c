// The loop a robot runs (paper Fig. 3, II.G): assess the object ahead, probe if unsure and learn,
// drive up to its near side and take the reference gist there ("before the robot starts traversing
// the object", paper II.G), then traverse it frame by frame behind the gist gate; when the gate opens,
// stop and verify again by touch ("performs a new haptic verification", paper III.D), learn, and go on
// or turn back; when the base gets stuck, relabel the object as not traversable and stop.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "feeler/agent/decision.hpp"
#include "feeler/agent/robot_base.hpp"
#include "feeler/agent/stuck_detector.hpp"
#include "feeler/antenna/clock.hpp"
#include "feeler/antenna/driver.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

/// The frame type a FrameSource captures.
template <class F>
using frame_of = decltype(std::declval<F&>().capture());

/// What the runner asks of the agent: Agent<...> is one, for frames of type F and antenna drivers D.
template <class A, class F, class D>
concept MissionAgent = AntennaDriver<D> && requires(A& a, const F& frame, D& driver, const Gist& g, double t) {
  { a.assess(frame, driver, t) } -> std::convertible_to<Decision<float>>;
  { a.reassess(driver, t) } -> std::convertible_to<Decision<float>>;
  a.begin_traversal(g, t);
  { a.begin_traversal(frame, t) } -> std::convertible_to<Gist>;
  { a.traverse_step(frame, t) } -> std::same_as<TraverseStep>;
  { a.stuck(t) } -> std::same_as<StuckReport>;
};

enum class MissionOutcome {
  Completed,   ///< drove goal_m through (or past) what it met
  TurnedBack,  ///< an assessment said not traversable: the caller plans around it
  Stuck,       ///< the base made no progress: the object was relabelled not traversable
  Undecided,   ///< an assessment gave no label (probe fault, nothing to probe): stopped, the safe choice
  GaveUp,      ///< max_steps or max_reassessments reached before the goal
};

inline const char* to_string(MissionOutcome o) {
  switch (o) {
    case MissionOutcome::Completed:
      return "completed";
    case MissionOutcome::TurnedBack:
      return "turned back";
    case MissionOutcome::Stuck:
      return "stuck";
    case MissionOutcome::Undecided:
      return "undecided";
    case MissionOutcome::GaveUp:
      return "gave up";
  }
  return "unknown";
}

/// One entry of the trace: every assessment, every progression step, every relabel, in order.
struct MissionEvent {
  /// Approach: a step towards the object's near side before the gate starts (no frame is read). Reference: the gate
  /// starts from a frame read there (`traverse.gist`); without an approach it starts from the last assessment's.
  enum class Kind { Assess, Approach, Reference, Step, Reassess, Stuck };
  Kind kind = Kind::Assess;
  double time_s = 0;
  std::size_t step = 0;   ///< progression steps driven so far
  double measured_m = 0;  ///< measured progress so far (sum of BaseMotion::measured_m)
  BaseMotion motion;      ///< Approach, Step, Stuck: this step's command and measurement
  /// Step: the frame's gist, |gist - reference| and whether the gate opened; Assess, Reassess, Reference: the gist.
  TraverseStep traverse;
  StuckDetector::State window;  ///< Approach, Step, Stuck: the detector's window after this step
  /// Assess, Reassess: what the agent did and why (the descriptor is left out; the Decision has it).
  Action action = Action::NoObject;
  Label label = Label::Unknown;
  std::size_t probe_moves = 0;  ///< antenna moves of this assessment's probe
  std::string reason;
  StuckReport relabel;  ///< Stuck: what the memory changed
};

inline const char* to_string(MissionEvent::Kind k) {
  switch (k) {
    case MissionEvent::Kind::Assess:
      return "assess";
    case MissionEvent::Kind::Approach:
      return "approach";
    case MissionEvent::Kind::Reference:
      return "reference";
    case MissionEvent::Kind::Step:
      return "step";
    case MissionEvent::Kind::Reassess:
      return "reassess";
    case MissionEvent::Kind::Stuck:
      return "stuck";
  }
  return "unknown";
}

struct MissionReport {
  MissionOutcome outcome = MissionOutcome::GaveUp;
  std::string reason;  ///< one sentence for the operator
  std::vector<MissionEvent> trace;
  std::size_t steps = 0;        ///< progression steps driven (the approach's included)
  std::size_t assessments = 0;  ///< the first one and every reassessment
  std::size_t probe_moves = 0;  ///< antenna moves over the mission
  double measured_m = 0;        ///< measured progress
  double commanded_m = 0;
};

/// The trace as CSV, one line per event (header first), for a user to print or save.
inline std::string trace_csv(const MissionReport& r) {
  std::string out =
      "kind,time_s,step,measured_m,commanded_step_m,measured_step_m,gist,difference,gate_open,window_commanded_m,"
      "window_measured_m,action,label,probe_moves,relabelled,added,reason\n";
  char buf[320];
  for (const MissionEvent& e : r.trace) {
    const bool assessed = e.kind == MissionEvent::Kind::Assess || e.kind == MissionEvent::Kind::Reassess;
    std::snprintf(buf, sizeof buf, "%s,%.3f,%zu,%.4f,%.4f,%.4f,%.5f,%.5f,%d,%.4f,%.4f,%s,%s,%zu,%s,%s,",
                  to_string(e.kind), e.time_s, e.step, e.measured_m, e.motion.commanded_m, e.motion.measured_m,
                  e.traverse.gist.value, e.traverse.difference, int(e.traverse.reassess), e.window.commanded_m,
                  e.window.measured_m, assessed ? to_string(e.action) : "", assessed ? to_string(e.label) : "",
                  e.probe_moves, e.relabel.relabelled ? std::to_string(*e.relabel.relabelled).c_str() : "",
                  e.relabel.added ? std::to_string(*e.relabel.added).c_str() : "");
    out += buf;
    std::string reason = e.reason;  // a CSV field: quoted, inner quotes doubled
    for (std::size_t i = reason.find('"'); i != std::string::npos; i = reason.find('"', i + 2))
      reason.insert(i, 1, '"');
    out += '"' + reason + "\"\n";
  }
  return out;
}

struct MissionSettings {
  double step_m = 0.05;  ///< one progression step between frames; not in the paper ("each new step of its progression")
  double goal_m = 1.5;   ///< measured progress that completes the mission; not in the paper (a waypoint's distance)
  std::size_t max_steps = 200;         ///< a mission that is slow but never stuck ends here; not in the paper
  std::size_t max_reassessments = 30;  ///< gate openings verified by touch before giving up; not in the paper
  /// Paper II.G: "a scene's reference gist is computed before the robot starts traversing the object". After the
  /// first assessment the robot drives up to the object's near side as it saw it (Decision::nearest_m, less
  /// camera_behind_front_m), with no gate but the stuck detector on, and takes the reference from a frame read
  /// there. Reassessments happen inside the object (the gate opened), so their own frame is the reference. false:
  /// the reference is the first assessment's frame too, however far ahead the object stands.
  bool approach_first = true;
  double camera_behind_front_m = 0;  ///< the camera's distance behind the robot's front face; not in the paper
  StuckDetector::Settings stuck = {};
};

template <ProbeClock Clock = SteadyClock>
class MissionRunner {
 public:
  using Settings = MissionSettings;

  MissionRunner() : MissionRunner(Settings{}) {}
  explicit MissionRunner(const Settings& s, Clock clock = Clock{})
      : s_(validated(s)), detector_(s.stuck), clock_(std::move(clock)) {}

  const Settings& settings() const { return s_; }

  /// Runs one mission from where the robot stands, facing the object (or open ground) ahead.
  template <RobotBase B, FrameSource F, AntennaDriver D, MissionAgent<frame_of<F>, D> A>
  MissionReport run(A& agent, B& base, F& camera, D& antenna) {
    MissionReport r;
    const double t0 = now();
    auto decision = agent.assess(camera.capture(), antenna, t0);
    note(r, MissionEvent::Kind::Assess, decision);
    for (bool first = true;; first = false) {
      if (!allows_driving(decision, r)) return stop(base, r);
      detector_.reset();
      const bool approach = first && s_.approach_first && decision.action != Action::NoObject &&
                            double(decision.nearest_m) - s_.camera_behind_front_m > kApproachTolerance_m;
      if (approach) {  // up to the near side, the last step shortened; measured progress says when it is there
        const double end_m = r.measured_m + double(decision.nearest_m) - s_.camera_behind_front_m;
        while (end_m - r.measured_m > kApproachTolerance_m) {
          if (const auto done = limit(base, r)) return *done;
          MissionEvent e = drive(base, r, std::min(s_.step_m, end_m - r.measured_m), MissionEvent::Kind::Approach);
          if (e.window.stuck) return stuck(agent, base, r, std::move(e));
          r.trace.push_back(std::move(e));
        }
      }
      if (approach) {  // the reference from a frame read at the near side
        MissionEvent ref;
        ref.kind = MissionEvent::Kind::Reference;
        ref.time_s = now();
        ref.step = r.steps;
        ref.measured_m = r.measured_m;
        ref.traverse.gist = agent.begin_traversal(camera.capture(), ref.time_s);
        r.trace.push_back(std::move(ref));
      } else {  // the assessment's own frame (its event holds the gist)
        agent.begin_traversal(decision.gist, now());
      }
      std::optional<Decision<float>> next;
      while (!next) {
        if (const auto done = limit(base, r)) return *done;
        MissionEvent e = drive(base, r, s_.step_m, MissionEvent::Kind::Step);
        if (e.window.stuck) return stuck(agent, base, r, std::move(e));
        e.traverse = agent.traverse_step(camera.capture(), e.time_s);
        const bool open = e.traverse.reassess;
        r.trace.push_back(std::move(e));
        if (!open) continue;
        if (r.assessments - 1 >= s_.max_reassessments)
          return finish(base, r, MissionOutcome::GaveUp, "the gate opened more than max_reassessments times");
        base.stop();  // paper III.D: "the robot stops and performs a new haptic verification"
        next = agent.reassess(antenna, now());
        note(r, MissionEvent::Kind::Reassess, *next);
      }
      decision = std::move(*next);
    }
  }

 private:
  static constexpr double kApproachTolerance_m = 1e-3;  // nearer than this the robot is at the near side

  double now() { return double(clock_.now_s()); }

  /// The goal reached or the steps spent: the mission's end, else nothing.
  template <RobotBase B>
  std::optional<MissionReport> limit(B& base, MissionReport& r) {
    if (r.measured_m >= s_.goal_m) return finish(base, r, MissionOutcome::Completed, "reached goal_m");
    if (r.steps >= s_.max_steps) return finish(base, r, MissionOutcome::GaveUp, "max_steps driven before goal_m");
    return std::nullopt;
  }

  template <class A, RobotBase B>
  static MissionReport stuck(A& agent, B& base, MissionReport& r, MissionEvent e) {
    e.kind = MissionEvent::Kind::Stuck;
    e.relabel = agent.stuck(e.time_s);
    r.trace.push_back(std::move(e));
    return finish(base, r, MissionOutcome::Stuck, "no measured progress over the stuck window");
  }

  template <class DecisionT>
  void note(MissionReport& r, MissionEvent::Kind kind, const DecisionT& d) {
    MissionEvent e;
    e.kind = kind;
    e.time_s = now();
    e.step = r.steps;
    e.measured_m = r.measured_m;
    e.action = d.action;
    e.label = d.label;
    e.traverse.gist = d.gist;
    e.probe_moves = d.probes();
    e.reason = d.reason;
    r.probe_moves += e.probe_moves;
    ++r.assessments;
    r.trace.push_back(std::move(e));
  }

  /// Whether the last assessment lets the robot drive on; sets the outcome when it does not.
  template <class DecisionT>
  static bool allows_driving(const DecisionT& d, MissionReport& r) {
    if (d.action == Action::NoObject || d.label == Label::Traversable) return true;
    if (d.label == Label::NotTraversable) {
      r.outcome = MissionOutcome::TurnedBack;
      r.reason = "not traversable: " + d.reason;
    } else {
      r.outcome = MissionOutcome::Undecided;
      r.reason = "no label: " + d.reason;
    }
    return false;
  }

  template <RobotBase B>
  MissionEvent drive(B& base, MissionReport& r, double distance_m, MissionEvent::Kind kind) {
    MissionEvent e;
    e.kind = kind;
    e.motion = base.drive(distance_m);
    FEELER_CHECK(std::isfinite(e.motion.commanded_m) && std::isfinite(e.motion.measured_m), "MissionRunner::run",
                 "the base reported a non-finite motion");
    ++r.steps;
    r.commanded_m += e.motion.commanded_m;
    r.measured_m += e.motion.measured_m;
    e.time_s = now();
    e.step = r.steps;
    e.measured_m = r.measured_m;
    e.window = detector_.update(e.motion);
    return e;
  }

  template <RobotBase B>
  static MissionReport stop(B& base, MissionReport& r) {
    base.stop();
    return std::move(r);
  }

  template <RobotBase B>
  static MissionReport finish(B& base, MissionReport& r, MissionOutcome o, const char* why) {
    r.outcome = o;
    r.reason = why;
    return stop(base, r);
  }

  static const Settings& validated(const Settings& s) {
    const char* where = "MissionSettings";
    FEELER_CHECK(std::isfinite(s.step_m) && s.step_m > 0, where, "step_m must be finite and > 0");
    FEELER_CHECK(std::isfinite(s.goal_m) && s.goal_m >= 0, where, "goal_m must be finite and >= 0");
    FEELER_CHECK(s.max_steps >= 1, where, "max_steps must be >= 1");
    FEELER_CHECK(std::isfinite(s.camera_behind_front_m), where, "camera_behind_front_m must be finite");
    return s;
  }

  Settings s_;
  StuckDetector detector_;
  Clock clock_;
};

}  // namespace feeler
