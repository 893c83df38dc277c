// The same run gives the same decisions after a restart: the agent journals its evidence in a PersistentMemory,
// and an agent built again on the journal replays it into its reliability model (docs/decisions.md "Evidence in
// the journal").
#include <doctest/doctest.h>

#include <stdlib.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "feeler/agent.hpp"
#include "feeler/descriptor.hpp"
#include "feeler/persistence/persistent_memory.hpp"
#include "feeler/sim.hpp"
#include "support/sim_fixtures.hpp"

using namespace feeler;
using feeler::test::small_camera;

namespace {
using JournalAgent = Agent<RecommendedDescriptor, PersistentMemory<>>;

struct JournalDir {  // a private temporary directory, removed with everything in it
  std::string path;
  JournalDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "feeler_agent_XXXXXX").string();
    path = mkdtemp(tmpl.data());
  }
  ~JournalDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

JournalAgent open_agent(const std::string& path) {
  PersistentMemory<>::Settings s;
  s.memory.layout = RecommendedDescriptor{}.layout();
  s.journal.fsync = FsyncPolicy::Never;
  s.origin = "rover";
  JournalAgent agent(sim::agent_settings(), RecommendedDescriptor{}, PersistentMemory<>::open(path, s),
                     sim::haptic_planner());
  agent.enter_context("yard");  // the place is the user's to set again after a restart
  return agent;
}

struct Step {  // what a decision was, to compare two runs
  Action action;
  Label label;
  MemoryCheck check;
  double estimate;
  std::size_t evidence;
  double draw;
  friend bool operator==(const Step&, const Step&) = default;
};

/// Encounters `from` .. `to` - 1 at times `from` ..: walls and rocks in turn (memory earns trust in them), and every
/// tenth flimsy canes, which the antenna passes and the robot then gets stuck in (a stuck event's evidence).
std::vector<Step> walk(JournalAgent& agent, int from, int to) {
  const auto camera = small_camera();
  std::vector<Step> out;
  for (int i = from; i < to; ++i) {
    const bool canes = i % 10 == 9;
    const sim::ObjectKind kind = canes   ? sim::ObjectKind::FlimsyCanes
                                 : i % 2 ? sim::ObjectKind::Wall
                                         : sim::ObjectKind::Rock;
    const std::uint64_t seed = 1000 + static_cast<std::uint64_t>(i);
    const sim::Scene scene = sim::make_scene(kind, seed);
    sim::SimAntenna antenna(scene.world, scene.T_world_camera);
    const auto d = agent.assess(camera.render(scene.world, scene.T_world_camera, seed), antenna, i);
    out.push_back({d.action, d.label, d.reliability.check, d.reliability.verdict.estimate,
                   d.reliability.verdict.evidence, d.reliability.draw});
    if (canes && d.label == Label::Traversable) CHECK(agent.stuck(i + 0.5).evidence_error.empty());
  }
  return out;
}
}  // namespace

TEST_CASE("the same run gives the same decisions after a restart: the evidence is journalled and replayed") {
  constexpr int kBefore = 40, kAfter = 30;
  JournalDir dir;
  std::vector<Step> straight;  // one agent throughout
  std::size_t evidence_before = 0;
  {
    JournalAgent agent = open_agent(dir.path + "/straight.journal");
    straight = walk(agent, 0, kBefore);
    evidence_before = agent.reliability().evidence(agent.context());
    for (const Step& s : walk(agent, kBefore, kBefore + kAfter)) straight.push_back(s);
  }
  std::vector<Step> restarted;  // the agent and its journal closed after kBefore encounters, then opened again
  {
    JournalAgent agent = open_agent(dir.path + "/restarted.journal");
    restarted = walk(agent, 0, kBefore);
    CHECK(agent.reliability().evidence(agent.context()) == evidence_before);
  }
  {
    JournalAgent agent = open_agent(dir.path + "/restarted.journal");
    CHECK(agent.context() == ContextKey{"rover", "yard"});
    CHECK(agent.memory().evidence_count() > 0);
    REQUIRE(evidence_before > 13);  // enough for memory to have earned trust somewhere
    CHECK(agent.reliability().evidence(agent.context()) == evidence_before);
    for (const Step& s : walk(agent, kBefore, kBefore + kAfter)) restarted.push_back(s);
  }
  REQUIRE(straight.size() == restarted.size());
  for (std::size_t i = 0; i < straight.size(); ++i) {
    CAPTURE(i);
    CHECK(straight[i] == restarted[i]);
  }
  int from_memory_after = 0;
  for (std::size_t i = kBefore; i < straight.size(); ++i) from_memory_after += straight[i].action == Action::FromMemory;
  CHECK(from_memory_after > 0);  // the trust earned before the restart acts after it
}
