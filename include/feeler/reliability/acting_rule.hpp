// The checks the agent makes before acting from memory, after the scene check (docs/decisions.md
// "Reliability"): novelty against the current context, the reliability model's verdict for this label in this
// context, then the exploration draw. The first that fails decides. feeler_evaluate --online runs this same rule.
#pragma once

#include <bit>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "feeler/memory/evidence.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/reliability/reliability_model.hpp"

namespace feeler {

/// Which check decided.
enum class MemoryCheck : unsigned char {
  Empty,       ///< the memory had nothing to recall: probe
  Novel,       ///< check 2: novel against the current context: probe
  Unreliable,  ///< check 3: the reliability estimate for this label here is below its target: probe
  Explored,    ///< check 4: memory would have acted, and the exploration draw probes it anyway
  Trusted,     ///< every check passed: act from memory
};

inline const char* to_string(MemoryCheck c) {
  switch (c) {
    case MemoryCheck::Empty:
      return "empty memory";
    case MemoryCheck::Novel:
      return "novel here";
    case MemoryCheck::Unreliable:
      return "unreliable here";
    case MemoryCheck::Explored:
      return "explored";
    case MemoryCheck::Trusted:
      return "trusted";
  }
  return "invalid";
}

/// The rule's answer for one recall: the model's verdict, the check that decided and why.
struct ReliabilityDecision {
  ContextKey context{};
  ReliabilityVerdict verdict{};
  MemoryCheck check = MemoryCheck::Empty;
  double draw = 1;     ///< the exploration draw, uniform in [0, 1): probed when below verdict.exploration_share
  std::string reason;  ///< one sentence for the operator

  bool act() const { return check == MemoryCheck::Trusted; }
  /// Whether memory would have acted without the exploration draw (what the evidence records).
  bool would_act() const { return check == MemoryCheck::Explored || check == MemoryCheck::Trusted; }
  EvidenceSource source() const {
    return check == MemoryCheck::Explored ? EvidenceSource::Exploration : EvidenceSource::Probe;
  }
  /// The confidence the planner's cutoff uses when this recall is probed: 0 (every target above the floor) for
  /// an exploration probe, which must check the decision memory would have taken, and for an empty memory.
  float probe_confidence() const {
    return check == MemoryCheck::Explored || check == MemoryCheck::Empty ? 0.0f : verdict.probe_confidence;
  }
};

/// A uniform draw in [0, 1) from a seed, the caller's time and the object's descriptor: the same encounter
/// draws the same number, also after a restart that replays the same evidence, and no draw depends on how many
/// decisions came before (those made from memory leave no trace to replay).
inline double exploration_draw(std::uint64_t seed, double time_s, std::span<const float> descriptor) {
  const auto mix = [](std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  std::uint64_t h = mix(seed + 0x9E3779B97F4A7C15ull);
  h = mix(h ^ std::bit_cast<std::uint64_t>(time_s + 0.0));  // + 0.0: -0 and +0 draw alike
  for (float v : descriptor) h = mix(h + 0x9E3779B97F4A7C15ull + std::bit_cast<std::uint32_t>(v + 0.0f));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

/// Checks 2 to 4 for `recall` in `context`, with the exploration draw `draw` (exploration_draw()).
template <ReliabilityModel R>
ReliabilityDecision ask_reliability(const R& model, const ContextKey& context, const Recall& recall, double draw) {
  ReliabilityDecision d;
  d.context = context;
  d.draw = draw;
  if (recall.label == Label::Unknown) {
    d.check = MemoryCheck::Empty;
    d.reason = "the memory is empty";
    return d;
  }
  d.verdict = model.judge(context, recall);
  if (d.verdict.novel) {
    d.check = MemoryCheck::Novel;
  } else if (!d.verdict.reliable) {
    d.check = MemoryCheck::Unreliable;
  } else if (draw < d.verdict.exploration_share) {
    d.check = MemoryCheck::Explored;
  } else {
    d.check = MemoryCheck::Trusted;
  }
  d.reason = std::string(to_string(d.check)) + ": " +
             (d.verdict.reason.empty() ? "estimate " + std::to_string(d.verdict.estimate) + " against target " +
                                             std::to_string(d.verdict.target)
                                       : d.verdict.reason);
  if (d.check == MemoryCheck::Explored)
    d.reason += "; probed anyway (exploration draw " + std::to_string(draw) + " < share " +
                std::to_string(d.verdict.exploration_share) + ")";
  return d;
}

/// The evidence a probe after decision `d` gives: what memory predicted against the probe's `outcome`.
inline Evidence evidence_of(const ReliabilityDecision& d, const Recall& recall, Label outcome,
                            std::optional<RecordId> record) {
  Evidence e;
  e.record = record;
  e.context = d.context;
  e.predicted = recall.label;
  e.confidence = recall.confidence;
  e.novelty = recall.novelty;
  e.would_act_from_memory = d.would_act();
  e.outcome = outcome;
  e.source = d.source();
  return e;
}

}  // namespace feeler
