// The agent asks its reliability slot before acting from memory (docs/decisions.md "Reliability"): the paper's
// fixed threshold decides as it always did; every probe of the default agent is evidence of what memory
// would have said, in the context the user entered; a stuck event is evidence against the decision; an
// exploration probe plans in full; trust is earned before memory acts.
#include <doctest/doctest.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "feeler/agent.hpp"
#include "feeler/descriptor.hpp"
#include "feeler/sim.hpp"
#include "support/sim_fixtures.hpp"

using namespace feeler;
using feeler::test::small_camera;

namespace {
struct Seen {
  Decision<float> decision;
  bool traversable = false;
};

/// Encounters with data set 1's kinds in turn, seeds from `seed0`, the time their index.
template <class AgentT>
std::vector<Seen> walk(AgentT& agent, int n, std::uint64_t seed0, double t0 = 0) {
  const auto camera = small_camera();
  std::vector<Seen> out;
  for (int i = 0; i < n; ++i) {
    const sim::ObjectKind kind = sim::kDataSet1[static_cast<std::size_t>(i) % sim::kDataSet1.size()];
    const std::uint64_t seed = seed0 + static_cast<std::uint64_t>(i);
    const sim::Scene scene = sim::make_scene(kind, seed);
    sim::SimAntenna antenna(scene.world, scene.T_world_camera);
    out.push_back({agent.assess(camera.render(scene.world, scene.T_world_camera, seed), antenna, t0 + i),
                   scene.object.traversable});
  }
  return out;
}

/// Trusts memory everywhere and asks for every such decision to be probed anyway.
struct ExploreAll {
  ReliabilityVerdict judge(const ContextKey&, const Recall& r) const {
    ReliabilityVerdict v;
    v.reliable = true;
    v.estimate = 1;
    v.probe_confidence = r.confidence;
    v.exploration_share = 1;
    return v;
  }
  void observe(const Evidence& e) { seen.push_back(e); }
  std::vector<Evidence> seen;
};
}  // namespace

TEST_CASE("the paper's rule through the slot: memory acts exactly when confident and not novel") {
  AgentSettings s = sim::agent_settings();
  FixedThresholdAgent<> agent(s, RecommendedDescriptor{}, Memory<>(RecommendedDescriptor{}.layout()),
                              sim::haptic_planner());
  int from_memory = 0;
  for (const Seen& e : walk(agent, 45, 300)) {
    const Decision<float>& d = e.decision;
    if (d.action == Action::NoObject) continue;
    const bool known = d.recall.label != Label::Unknown;
    const bool paper = known && d.recall.novelty <= s.max_novelty && d.recall.confidence >= s.skip_confidence;
    CHECK(d.reliability.act() == paper);
    if (paper) CHECK(d.action == Action::FromMemory);
    if (d.action == Action::Probed) CHECK(d.plan->cutoff == std::max(0.5f, d.recall.confidence));  // alpha 1
    from_memory += d.action == Action::FromMemory;
  }
  CHECK(from_memory > 5);
}

TEST_CASE("every probe is evidence of what memory would have said, in the context entered") {
  Agent<> agent(sim::agent_settings(), RecommendedDescriptor{}, Memory<>(RecommendedDescriptor{}.layout()),
                sim::haptic_planner());
  CHECK(agent.context() == ContextKey{});
  agent.enter_context("yard");
  CHECK(agent.context().place == "yard");
  std::size_t tests = 0;  // probes of a memory that had a vote to test
  for (const Seen& e : walk(agent, 30, 500)) {
    const Decision<float>& d = e.decision;
    if (d.action != Action::Probed) {
      CHECK_FALSE(d.evidence.has_value());
      continue;
    }
    tests += d.recall.label != Label::Unknown;
    REQUIRE(d.evidence.has_value());
    CHECK(d.evidence->context == agent.context());
    CHECK(d.evidence->predicted == d.recall.label);
    CHECK(d.evidence->confidence == d.recall.confidence);
    CHECK(d.evidence->outcome == d.label);
    CHECK(d.evidence->record == d.learned);
    CHECK(d.evidence->would_act_from_memory == d.reliability.would_act());
  }
  CHECK(agent.reliability().evidence(agent.context()) == tests);
  agent.enter_context("orchard");  // a new place: nothing is trusted there yet
  CHECK(agent.reliability().evidence(agent.context()) == 0);
  for (const Seen& e : walk(agent, 9, 700, 100)) CHECK(e.decision.action != Action::FromMemory);
}

TEST_CASE("the default agent earns trust before memory acts") {
  // Walls and rocks: memory holds only "not traversable" and is right every time, so it acts once 13 of its
  // predictions were checked (docs/decisions.md), never sooner, and (the exploration share aside) from then on.
  Agent<> agent(sim::agent_settings(), RecommendedDescriptor{}, Memory<>(RecommendedDescriptor{}.layout()),
                sim::haptic_planner());
  const auto camera = small_camera();
  int tested = 0, first_act = -1, acted_after = 0;
  for (int i = 0; i < 40; ++i) {
    const sim::ObjectKind kind = i % 2 ? sim::ObjectKind::Wall : sim::ObjectKind::Rock;
    const sim::Scene scene = sim::make_scene(kind, 1000 + static_cast<std::uint64_t>(i));
    sim::SimAntenna antenna(scene.world, scene.T_world_camera);
    const auto d =
        agent.assess(camera.render(scene.world, scene.T_world_camera, static_cast<std::uint64_t>(i)), antenna, i);
    REQUIRE(d.action != Action::NoObject);
    if (d.reliability.act() && first_act < 0) {
      first_act = i;
      CHECK(tested >= 13);
    }
    if (first_act >= 0) acted_after += d.reliability.act();
    tested += d.action == Action::Probed && d.recall.label != Label::Unknown;
  }
  REQUIRE(first_act >= 0);
  CHECK(first_act <= 25);
  CHECK(acted_after >= (40 - first_act) * 7 / 10);
}

TEST_CASE("a stuck event is evidence against the decision that led there") {
  const auto camera = small_camera();
  FixedThresholdAgent<LineHistogram<>, PaperMemory<>> probing(sim::agent_settings(2.0f), LineHistogram<>(),
                                                              PaperMemory<>(LineHistogram<>().layout()));
  // Flimsy canes: the antenna passes (Traversable), the robot gets stuck (paper III.D, object B).
  const sim::Scene scene = sim::make_scene(sim::ObjectKind::FlimsyCanes, 21);
  sim::SimAntenna antenna(scene.world, scene.T_world_camera);
  const auto d = probing.assess(camera.render(scene.world, scene.T_world_camera, 21), antenna, 0);
  REQUIRE(d.action == Action::Probed);
  REQUIRE(d.label == Label::Traversable);
  const StuckReport r = probing.stuck(1);
  REQUIRE(r.evidence.has_value());
  CHECK(r.evidence->source == EvidenceSource::Stuck);
  CHECK(r.evidence->outcome == Label::NotTraversable);
  CHECK(r.evidence->record == d.learned);
  CHECK(r.evidence->predicted == d.recall.label);
  CHECK(r.evidence->context == probing.context());
}

TEST_CASE("an exploration probe plans in full: it checks what memory would have decided") {
  Agent<RecommendedDescriptor, Memory<>, HapticPlanner<float>, PlanExecutor<>, GistGate, ExploreAll> agent(
      sim::agent_settings(), RecommendedDescriptor{}, Memory<>(RecommendedDescriptor{}.layout()),
      sim::haptic_planner());
  int explored = 0;
  for (const Seen& e : walk(agent, 12, 40)) {
    const Decision<float>& d = e.decision;
    if (d.reliability.check != MemoryCheck::Explored) continue;
    ++explored;
    REQUIRE(d.plan.has_value());
    CHECK(d.plan->cutoff == doctest::Approx(PlannerSettings<float>{}.score_floor));  // confidence 0: floor only
    if (d.action == Action::Probed) CHECK(d.evidence->source == EvidenceSource::Exploration);
  }
  CHECK(explored >= 10);
  CHECK(agent.reliability().seen.size() >= 10);
}

TEST_CASE("the exploration draw has its seed in the settings; the same run decides the same") {
  const auto run = [](std::uint64_t seed) {
    AgentSettings s = sim::agent_settings();
    s.exploration_seed = seed;
    Agent<> agent(s, RecommendedDescriptor{}, Memory<>(RecommendedDescriptor{}.layout()), sim::haptic_planner());
    std::vector<double> draws;
    for (const Seen& e : walk(agent, 20, 60)) draws.push_back(e.decision.reliability.draw);
    return draws;
  };
  CHECK(run(1) == run(1));
  CHECK(run(1) != run(2));
}

namespace {
/// A memory that journals evidence into a log the test keeps (as PersistentMemory journals it into its file).
struct JournalledMemory {
  Memory<> memory;
  std::vector<Evidence>* log;
  bool refuse = false;

  const DescriptorLayout& layout() const { return memory.layout(); }
  Recall recall(std::span<const float> d) const { return memory.recall(d); }
  AddResult add(std::span<const float> d, Label l, double t, Source s) { return memory.add(d, l, t, s); }
  void relabel(RecordId id, Label l, double t, Source s) { memory.relabel(id, l, t, s); }
  const std::string& origin() const {
    static const std::string robot = "rover";
    return robot;
  }
  Evidence add_evidence(Evidence e, double) {
    if (refuse) throw std::runtime_error("disk full");
    if (e.context.origin.empty()) e.context.origin = origin();
    log->push_back(e);
    return e;
  }
  template <class Sink>
  void replay_evidence(Sink&& sink) const {
    for (const Evidence& e : *log) sink(e);
  }
};
static_assert(AgentMemory<JournalledMemory> && EvidenceJournal<JournalledMemory> && HasOrigin<JournalledMemory>);
static_assert(!EvidenceJournal<Memory<>> && !HasOrigin<Memory<>>);
}  // namespace

TEST_CASE("a memory that journals evidence gets every probe's, and an agent built on it starts from it") {
  std::vector<Evidence> log;
  using JournalAgent = Agent<RecommendedDescriptor, JournalledMemory>;
  JournalAgent agent(sim::agent_settings(), RecommendedDescriptor{},
                     JournalledMemory{Memory<>(RecommendedDescriptor{}.layout()), &log}, sim::haptic_planner());
  CHECK(agent.context() == ContextKey{"rover", ""});  // the memory's robot
  agent.enter_context("yard");
  std::vector<Evidence> given;
  for (const Seen& e : walk(agent, 20, 900))
    if (e.decision.evidence) {
      CHECK(e.decision.evidence_error.empty());
      given.push_back(*e.decision.evidence);
    }
  REQUIRE(given.size() >= 10);
  CHECK(log == given);  // journalled as given, the origin the memory's
  CHECK(log.front().context == ContextKey{"rover", "yard"});
  // Built again on that journal, the model holds the same evidence as the first agent's.
  JournalAgent again(sim::agent_settings(), RecommendedDescriptor{},
                     JournalledMemory{Memory<>(RecommendedDescriptor{}.layout()), &log}, sim::haptic_planner());
  CHECK(again.reliability().evidence(ContextKey{"rover", "yard"}) == agent.reliability().evidence(agent.context()));
  CHECK(again.reliability().evidence(ContextKey{"rover", "yard"}) > 0);
}

TEST_CASE("evidence the journal refuses is still given to the model, and the decision says why it was not kept") {
  std::vector<Evidence> log;
  Agent<RecommendedDescriptor, JournalledMemory> agent(
      sim::agent_settings(), RecommendedDescriptor{},
      JournalledMemory{Memory<>(RecommendedDescriptor{}.layout()), &log, true}, sim::haptic_planner());
  std::size_t probed_with_vote = 0;
  for (const Seen& e : walk(agent, 12, 900)) {
    if (!e.decision.evidence) continue;
    CHECK(e.decision.evidence_error == "disk full");
    CHECK(e.decision.learned.has_value());  // the record itself was stored
    probed_with_vote += e.decision.recall.label != Label::Unknown;
  }
  CHECK(log.empty());
  CHECK(probed_with_vote > 0);
  CHECK(agent.reliability().evidence(agent.context()) == probed_with_vote);
}
