// A synthetic world for the reliability tests: every encounter's recall has the label, confidence and novelty
// the test gives, its nearest neighbour is the last record the robot learned in its context (none yet: a
// record from elsewhere), and a probe's outcome agrees with the recall with a known probability.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "feeler/core/random.hpp"
#include "feeler/reliability/acting_rule.hpp"

namespace synthetic {

inline feeler::Label other(feeler::Label l) {
  return l == feeler::Label::Traversable ? feeler::Label::NotTraversable : feeler::Label::Traversable;
}

template <feeler::ReliabilityModel Model>
struct World {
  Model model;
  feeler::SplitMix64 outcomes;
  std::uint64_t exploration_seed;
  std::map<feeler::ContextKey, feeler::RecordId> last_record;  // of the robot's context, for context novelty
  std::vector<feeler::Evidence> journal;                       // every evidence observed, in order
  feeler::RecordId next_id = 1;
  double time_s = 0;
  feeler::Label last_truth = feeler::Label::Unknown;  // of the last encounter, also when memory acted

  World(Model m, std::uint64_t seed) : model(std::move(m)), outcomes(seed), exploration_seed(seed ^ 0xE7) {}

  feeler::Recall recall(const feeler::ContextKey& context, feeler::Label label, float confidence, float novelty) const {
    feeler::Recall r;
    r.label = label;
    r.confidence = confidence;
    r.novelty = novelty;
    r.spread = 1.0f;
    const auto it = last_record.find(context);
    r.neighbors.push_back(
        {it == last_record.end() ? feeler::RecordId(1) << 60 : it->second, label, confidence, novelty});
    return r;
  }

  /// One encounter in `context` where memory says `label` at `confidence` and is right with probability p_right.
  feeler::ReliabilityDecision meet(const feeler::ContextKey& context, double p_right, feeler::Label label,
                                   float confidence = 0.95f, float novelty = 0.5f) {
    const feeler::Recall r = recall(context, label, confidence, novelty);
    const float key[1] = {static_cast<float>(time_s)};
    const feeler::ReliabilityDecision d =
        feeler::ask_reliability(model, context, r, feeler::exploration_draw(exploration_seed, time_s, key));
    time_s += 1;
    const feeler::Label truth = outcomes.chance(p_right) ? label : other(label);  // drawn every time: same worlds
    last_truth = truth;
    if (d.act()) return d;
    const feeler::RecordId id = next_id++;
    observe(feeler::evidence_of(d, r, truth, id));
    last_record[context] = id;
    return d;
  }

  void observe(const feeler::Evidence& e) {
    journal.push_back(e);
    model.observe(e);
  }
};

}  // namespace synthetic
