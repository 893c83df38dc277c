// What the agent decided about an object and why (paper Fig. 3): descriptor, recall, plan, probe,
// what the memory learned, and the time each stage took.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "feeler/agent/ground_estimator.hpp"
#include "feeler/antenna/probe_result.hpp"
#include "feeler/cloud/filter.hpp"
#include "feeler/core/label.hpp"
#include "feeler/gist/gist_meter.hpp"
#include "feeler/memory/evidence.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/memory/record.hpp"
#include "feeler/planner/plan.hpp"
#include "feeler/reliability/acting_rule.hpp"

namespace feeler {

enum class Action {
  NoObject,    ///< too few voxels in reach: nothing to assess
  FromMemory,  ///< memory trusted (Decision::reliability says why; or the plan kept no target): act on it, no probe
  Probed,      ///< probed, and the memory learned the outcome
  Undecided,   ///< the probe gave no label (Fault, Timeout, nothing to probe) and memory had none to offer (or
               ///< none trusted here)
};

inline const char* to_string(Action a) {
  switch (a) {
    case Action::NoObject:
      return "no object";
    case Action::FromMemory:
      return "from memory";
    case Action::Probed:
      return "probed";
    case Action::Undecided:
      return "undecided";
  }
  return "unknown";
}

/// Wall-clock seconds per stage (steady_clock); zero for stages that did not run.
struct StageTimes {
  double perceive_s = 0;  ///< one read of the frame: crop to reach + 1 cm voxels, and the gist
  double describe_s = 0;
  double recall_s = 0;
  double plan_s = 0;
  double execute_s = 0;
  double learn_s = 0;
  double total_s = 0;
};

template <class S = float>
struct Decision {
  Action action = Action::NoObject;
  Label label = Label::Unknown;  ///< what to do: Unknown only for NoObject and Undecided
  std::string reason;            ///< one sentence for the operator
  FilterCounts frame;            ///< the frame: kept = in reach above the ground, outside, non_finite
  std::size_t voxels = 0;        ///< object voxels (the descriptor's and the planner's input)
  /// How far ahead the object begins (agent/object_region.hpp, nearest_ahead): where the robot sees its near
  /// side, so a runner can drive up to it before traversing. 0 when there are too few voxels for an object.
  float nearest_m = 0;
  Gist gist;  ///< of the whole frame, read in the same pass: begin_traversal(gist) takes it
  std::optional<GroundEstimate<float>> ground;  ///< the frame's ground, when the agent estimates it
  std::vector<float> descriptor;
  Recall recall;  ///< neighbours, their votes and the confidence
  /// The checks before acting from memory (reliability/acting_rule.hpp): which one decided, and why. Set
  /// whenever there was an object to recall for.
  ReliabilityDecision reliability;
  std::optional<Plan<S>> plan;       ///< when the agent planned
  std::optional<ProbeResult> probe;  ///< when it executed the plan: outcome and trace
  std::optional<RecordId> learned;   ///< the record added from the probe
  std::string learn_error;           ///< why the memory could not store the probe's label (then no `learned`)
  std::optional<Evidence> evidence;  ///< what the probe told the reliability model: memory's prediction against it
  std::string evidence_error;        ///< why the memory could not journal that evidence (the model still has it)
  StageTimes times;

  std::size_t probes() const { return probe ? probe->trace.size() : 0; }  ///< antenna moves made
};

/// One progression step while traversing (paper II.G).
struct TraverseStep {
  Gist gist;
  std::size_t object_voxels = 0;  ///< within reach above the ground, in the same frame: what reassess() assesses
  double difference = 0;          ///< |gist - reference|
  bool reassess = false;          ///< the gate is open: stop and assess again
};

/// What getting stuck changed in the memory (paper Fig. 3: the object is not traversable after all).
struct StuckReport {
  std::optional<RecordId> relabelled;  ///< the encounter's own record, corrected in place
  std::optional<RecordId> added;       ///< the encounter had no record (acted on memory): one is added
  std::optional<Evidence> evidence{};  ///< against the decision that led there, given to the reliability model
  std::string evidence_error{};        ///< why the memory could not journal that evidence (it was still given)
  bool changed() const { return relabelled || added; }
};

}  // namespace feeler
