// The contract of the agent's reliability slot: how far the memory's recall can be trusted in the context the
// robot is in, measured from the robot's own probes (each probe also tests what memory would have said).
// MeasuredReliability is the default, FixedThreshold the paper's rule; examples/extending has one of your own.
#pragma once

#include <concepts>
#include <cstddef>
#include <limits>
#include <string>

#include "feeler/memory/evidence.hpp"
#include "feeler/memory/recall.hpp"

namespace feeler {

/// What a reliability model says about one recall in one context: the acting rule's checks 2 and 3 (novelty
/// against the context, then reliability) and how much checking it wants (check 4's share).
struct ReliabilityVerdict {
  /// Check 2: the recall is novel against this context (probe whatever the vote).
  bool novel = false;
  /// Check 3: memory may be trusted for this label here (estimate >= target).
  bool reliable = false;
  /// The model's figure for P(memory right | context, label, recall); the default model's is a lower credible
  /// bound. Compared with `target`.
  double estimate = 0;
  double target = 1;  ///< what `estimate` must reach for this label
  /// Check 4: the share, in [0, 1], of would-be memory decisions to probe anyway, so that they stay checked.
  double exploration_share = 0;
  /// The confidence the planner's cutoff uses when this recall is probed (paper II.F: probes shorten as memory
  /// earns trust), in [0, 1].
  float probe_confidence = 0;
  /// When the probe planned with probe_confidence keeps no target (its cutoff above every point), whether memory
  /// acts, as the paper's probe that shortened to nothing; else the agent plans again in full, and with nothing
  /// to probe even then the decision is Undecided.
  bool act_when_nothing_to_probe = false;
  /// Distance to the nearest record of this context over the memory's spread (+inf when none is near).
  float context_novelty = std::numeric_limits<float>::infinity();
  std::size_t evidence = 0;  ///< observations of this context behind the estimate
  std::string reason;        ///< one sentence for the operator (may be empty: the estimate against the target says it)
};

/// The reliability slot:
///   - `cr.judge(context, recall)` -> ReliabilityVerdict, from evidence observed so far only (a const call);
///   - `r.observe(evidence)`: one probe's (or one stuck event's) evidence, in the order they happened.
/// A model is a function of the evidence it observed: replaying the same evidence gives the same verdicts.
template <class R>
concept ReliabilityModel = requires(R& r, const R& cr, const ContextKey& c, const Recall& recall, const Evidence& e) {
  { cr.judge(c, recall) } -> std::same_as<ReliabilityVerdict>;
  r.observe(e);
};

}  // namespace feeler
