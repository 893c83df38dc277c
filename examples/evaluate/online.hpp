// The online (prequential) protocol of feeler_evaluate --online: each place's segments arrive in seeded orders,
// and for each one the acting rule decides from what came before (act from memory, or probe and learn the true
// label), before the segment's label is read. README.md "--online" states the protocol.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "feeler/core/random.hpp"
#include "feeler/memory/memory.hpp"
#include "feeler/reliability/acting_rule.hpp"

namespace feeler_examples {

/// Segments already described: one descriptor, label and place each.
struct OnlineData {
  std::vector<std::vector<float>> descriptors;
  std::vector<feeler::Label> labels;
  std::vector<std::size_t> places;  ///< index into place_names
  std::vector<std::string> place_names;
};

/// What one rule did with the encounters counted. `wrong` and `obstacle_as_traversable` count memory decisions.
struct OnlineCounts {
  std::size_t encounters = 0, probed = 0, from_memory = 0, wrong = 0, obstacle_as_traversable = 0;
  std::size_t explored = 0;  ///< probes made by the exploration draw (counted in probed too)
  std::size_t novel = 0;     ///< probes made because the recall was novel against the context

  OnlineCounts& operator+=(const OnlineCounts& o) {
    encounters += o.encounters, probed += o.probed, from_memory += o.from_memory, wrong += o.wrong;
    obstacle_as_traversable += o.obstacle_as_traversable, explored += o.explored, novel += o.novel;
    return *this;
  }
};

struct OnlineResult {
  OnlineCounts total;
  std::map<std::string, OnlineCounts> per_place;
};

/// One decision of the protocol, for the no-leak test: what the rule chose and which label it acted on.
struct OnlineStep {
  feeler::MemoryCheck check = feeler::MemoryCheck::Empty;
  feeler::Label acted = feeler::Label::Unknown;  ///< the memory's label when acting from memory
};

/// A robot's state through the protocol: its memory, its reliability model, its clock and its context.
template <class MemoryT, feeler::ReliabilityModel Model>
class OnlineRobot {
 public:
  OnlineRobot(MemoryT memory, Model model, std::uint64_t exploration_seed)
      : memory_(std::move(memory)), model_(std::move(model)), seed_(exploration_seed) {}

  void enter_context(const std::string& place) { context_.place = place; }

  /// Decides on `descriptor`, then reads its label through `label()` only when it probes (or to score a memory
  /// decision, after deciding): the decision never depends on it.
  template <class LabelOf>
  OnlineStep encounter(std::span<const float> descriptor, LabelOf&& label, OnlineCounts* counts) {
    using namespace feeler;
    const Recall recall = memory_.recall(descriptor);
    const double draw = exploration_draw(seed_, time_s_, descriptor);
    const ReliabilityDecision d = ask_reliability(model_, context_, recall, draw);
    OnlineStep step{d.check, d.act() ? recall.label : Label::Unknown};
    const double now = time_s_;
    time_s_ += 1;
    if (d.act()) {
      if (counts) {
        const Label truth = label();
        ++counts->encounters, ++counts->from_memory;
        counts->wrong += recall.label != truth;
        counts->obstacle_as_traversable += recall.label == Label::Traversable && truth == Label::NotTraversable;
      }
      return step;
    }
    const Label truth = label();  // the probe's outcome
    const RecordId id = memory_.add(descriptor, truth, now, Source::Probe).id;
    model_.observe(evidence_of(d, recall, truth, id));
    if (counts) {
      ++counts->encounters, ++counts->probed;
      counts->explored += d.check == MemoryCheck::Explored;
      counts->novel += d.check == MemoryCheck::Novel;
    }
    return step;
  }

  const MemoryT& memory() const { return memory_; }
  const Model& model() const { return model_; }

 private:
  MemoryT memory_;
  Model model_;
  std::uint64_t seed_;
  feeler::ContextKey context_{};
  double time_s_ = 0;
};

/// The segments of place `p` in the seeded order `seed` (Fisher-Yates over SplitMix64).
inline std::vector<std::size_t> place_order(const OnlineData& data, std::size_t p, std::uint64_t seed) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < data.places.size(); ++i)
    if (data.places[i] == p) order.push_back(i);
  feeler::SplitMix64 rng(seed);
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
  return order;
}

/// The protocol for one rule: for every place and every seed, a fresh robot (`make_robot(seed)`) meets the place
/// from an empty memory, or (`with_prior`) after working through every other place in turn, each in its order
/// for the same seed; only the place's own encounters are counted. `declare_places`: the robot is told each
/// time it enters a place (enter_context), else it must notice the change itself.
template <class MakeRobot>
OnlineResult run_online(const OnlineData& data, const std::vector<std::uint64_t>& seeds, bool with_prior,
                        bool declare_places, MakeRobot&& make_robot) {
  OnlineResult out;
  for (std::size_t p = 0; p < data.place_names.size(); ++p) {
    OnlineCounts& place = out.per_place[data.place_names[p]];
    for (std::uint64_t seed : seeds) {
      auto robot = make_robot(seed);
      const auto meet = [&](std::size_t q, OnlineCounts* counts) {
        if (declare_places) robot.enter_context(data.place_names[q]);
        for (std::size_t i : place_order(data, q, seed))
          robot.encounter(
              std::span<const float>(data.descriptors[i]), [&] { return data.labels[i]; }, counts);
      };
      if (with_prior)
        for (std::size_t q = 0; q < data.place_names.size(); ++q)
          if (q != p) meet(q, nullptr);
      meet(p, &place);
    }
    out.total += place;
  }
  return out;
}

}  // namespace feeler_examples
