// Runs a haptic plan on any AntennaDriver (paper II.F, Fig. 5): stretch to the
// furthest target's range, then visit the targets in order. The first Blocked means "not
// traversable", all Reached "traversable"; a Fault or a timeout is an error and never a label.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "feeler/antenna/clock.hpp"
#include "feeler/antenna/driver.hpp"
#include "feeler/antenna/kinematics.hpp"
#include "feeler/antenna/probe_result.hpp"

namespace feeler {

/// What the executor runs: `targets`, each with its `joints`, and an optional `approach` (the planner's
/// Plan; antenna/ does not depend on planner/, so any type of that shape is accepted).
template <class P>
concept JointPlan = requires(const P& plan) {
  { plan.approach } -> std::convertible_to<const std::optional<JointTarget>&>;
  { plan.targets.size() } -> std::convertible_to<std::size_t>;
  { plan.targets.begin()->joints } -> std::convertible_to<const JointTarget&>;
};

template <ProbeClock Clock = SteadyClock>
class PlanExecutor {
 public:
  struct Settings {
    /// Longest a single move may take; not in the paper. move_to is synchronous and cannot be
    /// interrupted, so a move that returns later than this is a Timeout whatever it answered:
    /// a late answer from a stalled link is not evidence. Infinity disables the check.
    double move_timeout_s = 10.0;
    bool approach_first = true;  ///< paper Fig. 5: stretch to the furthest range before the targets
  };

  PlanExecutor() : PlanExecutor(Settings{}) {}
  explicit PlanExecutor(const Settings& settings, const AntennaKinematics& kinematics = AntennaKinematics{},
                        Clock clock = Clock{})
      : settings_(settings), kinematics_(kinematics), clock_(std::move(clock)) {
    FEELER_CHECK(!std::isnan(settings.move_timeout_s) && settings.move_timeout_s > 0, "PlanExecutor::Settings",
                 "move_timeout_s must be > 0 (infinity: no timeout)");
  }

  const Settings& settings() const { return settings_; }

  /// Runs `plan` (its approach move first when approach_first). Throws InvalidArgument before
  /// any motion when a command is outside the kinematics' limits.
  template <AntennaDriver D, JointPlan P>
  ProbeResult execute(D& driver, const P& plan) const {
    std::vector<JointTarget> targets;
    targets.reserve(plan.targets.size());
    for (const auto& t : plan.targets) targets.push_back(t.joints);
    return execute(driver, targets, plan.approach);
  }

  /// Runs joint targets in the given order, after `approach` when given and approach_first.
  template <AntennaDriver D>
  ProbeResult execute(D& driver, std::span<const JointTarget> targets,
                      const std::optional<JointTarget>& approach = std::nullopt) const {
    ProbeResult out;
    if (targets.empty()) {
      out.message = "the plan has no target";
      return out;
    }
    const bool do_approach = settings_.approach_first && approach.has_value();
    if (do_approach) check_limits(*approach, "the approach move");
    for (std::size_t i = 0; i < targets.size(); ++i) check_limits(targets[i], "target " + std::to_string(i));

    if (do_approach && !run(driver, ProbeStep::Kind::Approach, kNoStep, *approach, out)) return out;
    for (std::size_t i = 0; i < targets.size(); ++i)
      if (!run(driver, ProbeStep::Kind::Target, i, targets[i], out)) return out;
    out.outcome = ProbeOutcome::Traversable;
    out.label = Label::Traversable;
    return out;
  }

 private:
  void check_limits(const JointTarget& t, const std::string& what) const {
    FEELER_CHECK(kinematics_.within_limits(t), "PlanExecutor::execute", what + " is outside the antenna's limits");
  }

  /// One move; false when it ended the probe (the outcome is then set).
  template <AntennaDriver D>
  bool run(D& driver, ProbeStep::Kind kind, std::size_t target, const JointTarget& command, ProbeResult& out) const {
    ProbeStep step{kind, target, command, {}, 0, false};
    const double start_s = clock_.now_s();
    step.result = driver.move_to(command);
    step.duration_s = std::max(0.0, double(clock_.now_s()) - start_s);
    step.timed_out = step.duration_s > settings_.move_timeout_s;
    out.total_s += step.duration_s;
    out.trace.push_back(step);
    const std::size_t index = out.trace.size() - 1;
    const std::string name =
        kind == ProbeStep::Kind::Approach ? "the approach move" : "target " + std::to_string(target);
    if (step.timed_out) {
      out.outcome = ProbeOutcome::Timeout;
      out.message = name + " took " + std::to_string(step.duration_s) + " s, over move_timeout_s";
    } else if (step.result.status == MoveStatus::Fault) {
      out.outcome = ProbeOutcome::Fault;
      out.message = name + ": " + (step.result.message.empty() ? "driver fault" : step.result.message);
    } else if (step.result.status == MoveStatus::Blocked) {
      out.outcome = ProbeOutcome::NotTraversable;
      out.label = Label::NotTraversable;
    } else {
      return true;
    }
    out.final_step = index;
    return false;
  }

  Settings settings_;
  AntennaKinematics kinematics_;
  mutable Clock clock_;
};

}  // namespace feeler
