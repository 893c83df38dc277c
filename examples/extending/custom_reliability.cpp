// Write your own reliability model: how far the memory's recall can be trusted in the context the robot is in.
// This one keeps, per context and predicted label, the outcomes of the last 20 probes, and trusts memory when
// 19 of them were right; it probes a fifth of the decisions it would take from memory, so they stay checked.
// A ReliabilityModel answers judge(context, recall) from the evidence it observed so far, and observe(evidence)
// takes each probe's evidence in order. The acting rule (and the agent) then asks it before acting from memory.
#include <cstdio>
#include <deque>
#include <map>
#include <utility>

#include "feeler/core/random.hpp"
#include "feeler/reliability/acting_rule.hpp"

class RecentWindow {
 public:
  feeler::ReliabilityVerdict judge(const feeler::ContextKey& context, const feeler::Recall& recall) const {
    feeler::ReliabilityVerdict v;
    const auto it = windows_.find({context, recall.label});
    int right = 0, seen = 0;
    if (it != windows_.end())
      for (const bool r : it->second) right += r, ++seen;
    v.estimate = seen == kWindow ? right / double(kWindow) : 0.0;  // a full window, or no trust yet
    v.target = 19.0 / kWindow;
    v.reliable = v.estimate >= v.target;
    v.novel = !(recall.novelty <= 3.0f);  // novelty as the memory measures it
    v.exploration_share = 0.2;
    v.evidence = static_cast<std::size_t>(seen);
    v.reason = std::to_string(right) + " of the last " + std::to_string(seen) + " probes right here";
    return v;
  }

  void observe(const feeler::Evidence& e) {
    if (e.predicted == feeler::Label::Unknown) return;
    std::deque<bool>& w = windows_[{e.context, e.predicted}];
    w.push_back(e.predicted == e.outcome);
    if (w.size() > kWindow) w.pop_front();
  }

 private:
  static constexpr std::size_t kWindow = 20;
  std::map<std::pair<feeler::ContextKey, feeler::Label>, std::deque<bool>> windows_;
};
static_assert(feeler::ReliabilityModel<RecentWindow>);

int main() {
  // A memory that says "not traversable" at confidence 0.9 everywhere: right 99% of the time in the orchard,
  // 50% in the vineyard. The robot is not told it moved.
  RecentWindow model;
  feeler::SplitMix64 world(1);
  const feeler::ContextKey here{"robot-1", "orchard"};
  feeler::Recall r;
  r.label = feeler::Label::NotTraversable;
  r.confidence = 0.9f;
  r.novelty = 0.8f;
  int acted[2] = {}, probed[2] = {};
  for (int i = 0; i < 400; ++i) {
    const int place = i < 200 ? 0 : 1;
    const float key[1] = {float(i)};
    const feeler::ReliabilityDecision d = feeler::ask_reliability(model, here, r, feeler::exploration_draw(7, i, key));
    const bool right = world.chance(place == 0 ? 0.99 : 0.5);
    if (d.act()) {
      ++acted[place];
      continue;
    }
    ++probed[place];  // the probe's outcome is the evidence
    model.observe(feeler::evidence_of(d, r, right ? r.label : feeler::Label::Traversable, std::nullopt));
  }
  std::printf("orchard: %d from memory, %d probed; vineyard: %d from memory, %d probed\n", acted[0], probed[0],
              acted[1], probed[1]);
  return acted[0] > 100 && acted[1] < 20 ? 0 : 1;
}
