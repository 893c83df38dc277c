// What running a haptic plan gave (paper II.F): the outcome, the label only
// when the probe earned one, and the trace of every move with its answer and duration.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "feeler/antenna/driver.hpp"
#include "feeler/core/label.hpp"

namespace feeler {

enum class ProbeOutcome {
  Traversable,     ///< every move reached its target
  NotTraversable,  ///< a move was blocked: the haptic cue
  Fault,           ///< the driver reported a fault: an error, never a label
  Timeout,         ///< a move took longer than move_timeout_s: an error, never a label
  NothingToProbe,  ///< the plan had no target: no evidence, never a label
};

inline const char* to_string(ProbeOutcome o) {
  switch (o) {
    case ProbeOutcome::Traversable:
      return "traversable";
    case ProbeOutcome::NotTraversable:
      return "not traversable";
    case ProbeOutcome::Fault:
      return "fault";
    case ProbeOutcome::Timeout:
      return "timeout";
    case ProbeOutcome::NothingToProbe:
      return "nothing to probe";
  }
  return "unknown";
}

inline constexpr std::size_t kNoStep = static_cast<std::size_t>(-1);

struct ProbeStep {
  enum class Kind { Approach, Target };
  Kind kind = Kind::Target;
  std::size_t target = kNoStep;  ///< Target: index into the plan's targets
  JointTarget command;           ///< what the driver was asked
  MoveResult result;             ///< what it answered
  double duration_s = 0;         ///< measured around move_to
  bool timed_out = false;        ///< duration_s > move_timeout_s (the answer is then disregarded)
};

struct ProbeResult {
  ProbeOutcome outcome = ProbeOutcome::NothingToProbe;
  std::optional<Label> label;        ///< set only for Traversable / NotTraversable
  std::vector<ProbeStep> trace;      ///< every move tried, in order; the last one ended the probe
  std::size_t final_step = kNoStep;  ///< index in trace of the step that blocked, faulted or timed out
  double total_s = 0;                ///< sum of the moves' durations
  std::string message;               ///< Fault / Timeout / NothingToProbe: what went wrong, for the operator

  /// True when the probe produced a label (the memory may learn from it).
  bool labelled() const { return label.has_value(); }
};

}  // namespace feeler
