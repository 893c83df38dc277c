// The paper's acting rule (paper II.A: "when confidence rises to a certain level the interaction is skipped
// altogether"): act on memory at a fixed confidence, unless the object is novel. It learns nothing from
// evidence, in any context; the paper's experiments use it so their results stay as they were.
#pragma once

#include <cmath>
#include <string>

#include "feeler/core/check.hpp"
#include "feeler/reliability/reliability_model.hpp"

namespace feeler {

class FixedThreshold {
 public:
  struct Settings {
    /// A recall at least this confident acts on memory. For the memory's calibrated confidence (exponential
    /// similarity, width 8 spreads) recalls at 0.8 or more were right 99.9% of the time in simulation
    /// (docs/decisions.md); with the paper's 1 - d the demo uses 0.9. > 1 never acts.
    float skip_confidence = 0.8f;
    /// A recall whose nearest record is farther than this many spreads (Recall::novelty) is novel: probed
    /// whatever its vote. Infinity never calls an object novel. Not in the paper (1 - d has no spread).
    float max_novelty = 3.0f;
  };

  FixedThreshold() : FixedThreshold(Settings{}) {}
  explicit FixedThreshold(const Settings& s) : settings_(validated(s)) {}

  const Settings& settings() const { return settings_; }

  ReliabilityVerdict judge(const ContextKey&, const Recall& r) const {
    ReliabilityVerdict v;
    v.context_novelty = r.novelty;
    v.estimate = r.confidence;
    v.probe_confidence = r.confidence;   // the paper's cutoff: alpha times the recall's confidence...
    v.act_when_nothing_to_probe = true;  // ...and a probe cut to nothing acts on memory
    v.target = settings_.skip_confidence;
    v.novel = r.label != Label::Unknown && !(r.novelty <= settings_.max_novelty);
    v.reliable = r.label != Label::Unknown && r.confidence >= settings_.skip_confidence;
    // the agent's reasons as they always read (the demo's traces quote them)
    if (v.novel)
      v.reason = "novel object: nearest record " + std::to_string(r.novelty) + " spreads away";
    else if (v.reliable)
      v.reason = "recall confidence " + std::to_string(r.confidence) + " >= skip_confidence";
    return v;
  }

  void observe(const Evidence&) {}  ///< a fixed rule learns nothing

 private:
  static const Settings& validated(const Settings& s) {
    FEELER_CHECK(!std::isnan(s.skip_confidence) && s.skip_confidence >= 0, "FixedThreshold",
                 "skip_confidence must be >= 0 (> 1: never skip)");
    FEELER_CHECK(!std::isnan(s.max_novelty) && s.max_novelty > 0, "FixedThreshold",
                 "max_novelty must be > 0 (infinity: never novel)");
    return s;
  }

  Settings settings_;
};

}  // namespace feeler
