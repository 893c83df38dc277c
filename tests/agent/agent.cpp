// The agent's workflow (paper Fig. 3) end to end in simulation: learning from an empty memory,
// probing less as it learns, no label from a Fault, stuck corrections, determinism.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "feeler/agent.hpp"
#include "feeler/descriptor.hpp"
#include "feeler/memory/journal_error.hpp"
#include "feeler/sim.hpp"
#include "support/sim_fixtures.hpp"

using namespace feeler;
using feeler::test::small_camera;

namespace {

// Thresholds of ours for the paper's confidence 1 - d (the paper gives neither): skip at 0.9, plan with alpha = 0.8.
constexpr float kPaperSkip = 0.9f;
constexpr float kPaperAlpha = 0.8f;

// The paper's agent (line histogram, weighted L1, similarity 1 - d, the fixed skip threshold): the workflow
// tests check the paper's behaviour with the paper's confidence map.
using PaperAgent = FixedThresholdAgent<LineHistogram<>, PaperMemory<>>;
PaperAgent make_agent(float skip = kPaperSkip) {
  const LineHistogram<> histogram;
  return PaperAgent(sim::agent_settings(skip), histogram, PaperMemory<>(histogram.layout()),
                    sim::haptic_planner(kPaperAlpha));
}

struct Encounter {
  sim::ObjectKind kind;
  std::uint64_t seed;
};

// Rounds over data set 1 in a seeded order; seeds differ per round (another approach).
std::vector<Encounter> sequence(int rounds, std::uint64_t seed0) {
  std::vector<Encounter> out;
  std::uint64_t x = seed0;
  for (int r = 0; r < rounds; ++r) {
    std::vector<sim::ObjectKind> kinds(sim::kDataSet1.begin(), sim::kDataSet1.end());
    for (std::size_t i = kinds.size() - 1; i > 0; --i) {  // Fisher-Yates on a 64-bit LCG
      x = x * 6364136223846793005ULL + 1442695040888963407ULL;
      std::swap(kinds[i], kinds[(x >> 33) % (i + 1)]);
    }
    for (auto k : kinds)
      out.push_back({k, seed0 + 100 * static_cast<std::uint64_t>(r) + static_cast<std::uint64_t>(k)});
  }
  return out;
}

struct Outcome {
  Decision<float> decision;
  bool truth = false;
};

Outcome meet(PaperAgent& agent, const sim::DepthCamera& camera, const Encounter& e, double time_s) {
  const sim::Scene scene = sim::make_scene(e.kind, e.seed);
  const Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, e.seed ^ 0x5eedULL);
  sim::SimAntenna antenna(scene.world, scene.T_world_camera);
  return {agent.assess(frame, antenna, time_s), scene.object.traversable};
}

/// Answers `reached` moves with Reached, then Fault.
struct FaultingDriver {
  int reached = 0;
  int calls = 0;
  MoveResult move_to(const JointTarget&) {
    ++calls;
    if (calls <= reached) return MoveResult::reached();
    return MoveResult::fault("simulated link loss");
  }
};
static_assert(AntennaDriver<FaultingDriver>);

struct CountingDriver {
  int calls = 0;
  MoveResult move_to(const JointTarget&) {
    ++calls;
    return MoveResult::reached();
  }
};

}  // namespace

TEST_CASE("from an empty memory the agent learns data set 1 and probes less as it learns") {
  const auto camera = small_camera();
  PaperAgent agent = make_agent();
  constexpr int kRounds = 6;
  const auto train = sequence(kRounds, 11);
  std::vector<double> moves(kRounds, 0.0), targets(kRounds, 0.0);
  for (std::size_t i = 0; i < train.size(); ++i) {
    const Outcome o = meet(agent, camera, train[i], double(i));
    REQUIRE(o.decision.action != Action::NoObject);
    if (i == 0) CHECK(o.decision.action == Action::Probed);  // empty memory: nothing to recall
    if (o.decision.action == Action::Probed) CHECK(o.decision.learned.has_value());
    if (o.decision.label != Label::Unknown) CHECK(o.decision.action != Action::Undecided);
    const std::size_t round = i / sim::kDataSet1.size();
    moves[round] += double(o.decision.probes());
    targets[round] += o.decision.plan ? double(o.decision.plan->targets.size()) : 0.0;
  }
  for (int r = 0; r < kRounds; ++r)
    MESSAGE("round " << r << ": " << targets[r] << " targets, " << moves[r] << " moves");
  // Planned targets follow the confidence (cutoff alpha c); moves also depend on where a block comes.
  CHECK(targets[3] + targets[4] + targets[5] < 0.8 * (targets[0] + targets[1] + targets[2]));
  CHECK(moves[3] + moves[4] + moves[5] < moves[0] + moves[1] + moves[2]);
  CHECK(agent.memory().size() >= 9);

  // Held-out instances (unseen seeds): recall alone, no probing.
  int correct = 0, total = 0;
  std::vector<int> kind_correct(sim::kDataSet1.size(), 0);
  for (std::size_t k = 0; k < sim::kDataSet1.size(); ++k) {
    for (std::uint64_t j = 0; j < 3; ++j) {
      const sim::ObjectKind kind = sim::kDataSet1[k];
      const sim::Scene scene = sim::make_scene(kind, 9000 + 10 * j + k);
      const Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, 77 + j);
      const auto object = agent.perceive(frame);
      const Recall r = agent.memory().recall(agent.describe(object.centroids));
      const bool ok = (r.label == Label::Traversable) == scene.object.traversable;
      correct += ok;
      kind_correct[k] += ok;
      ++total;
    }
  }
  MESSAGE("held-out accuracy " << correct << "/" << total);
  CHECK(double(correct) / total > 0.65);  // chance is 0.5 (binary), 4 of 9 kinds traversable
  const auto kinds_learned = std::count_if(kind_correct.begin(), kind_correct.end(), [](int c) { return c >= 2; });
  CHECK(kinds_learned >= 6);
}

TEST_CASE("a Fault never becomes a label and the memory does not learn from it") {
  const auto camera = small_camera();
  PaperAgent agent = make_agent(2.0f);  // never skip: every assessment probes
  const sim::Scene scene = sim::make_scene(sim::ObjectKind::Shrub, 5);
  const Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, 5);
  for (int reached : {0, 1, 3}) {
    FaultingDriver driver{reached, 0};
    const auto d = agent.assess(frame, driver, 0);
    CHECK(d.action == Action::Undecided);
    CHECK(d.label == Label::Unknown);
    REQUIRE(d.probe.has_value());
    CHECK(d.probe->outcome == ProbeOutcome::Fault);
    CHECK_FALSE(d.learned.has_value());
    CHECK(agent.memory().empty());
    CHECK(driver.calls == reached + 1);
  }
  // With a memory that knows the object, a Fault still gives no label (the recall is reported).
  sim::SimAntenna antenna(scene.world, scene.T_world_camera);
  const auto learned = agent.assess(frame, antenna, 1);
  REQUIRE(learned.action == Action::Probed);
  FaultingDriver driver{0, 0};
  const sim::Scene other = sim::make_scene(sim::ObjectKind::Shrub, 6);  // another approach: confidence < 1
  const auto d = agent.assess(camera.render(other.world, other.T_world_camera, 6), driver, 2);
  REQUIRE(d.plan.has_value());
  CHECK_FALSE(d.plan->empty());
  CHECK(d.recall.label == Label::Traversable);
  CHECK(d.label == Label::Unknown);
  CHECK(d.action == Action::Undecided);
  CHECK(agent.memory().size() == 1);
  const StuckReport stuck = agent.stuck(3);
  CHECK_FALSE(stuck.relabelled.has_value());  // the faulted encounter has no record to correct
  CHECK(stuck.added.has_value());             // being stuck is evidence in its own right
  CHECK(agent.memory().find(*stuck.added)->provenance.source == Source::Stuck);
}

TEST_CASE("above the skip threshold the agent acts on memory without moving the antenna") {
  const auto camera = small_camera();
  PaperAgent agent = make_agent(0.0f);  // always skip once the memory has a label
  const sim::Scene scene = sim::make_scene(sim::ObjectKind::Rock, 3);
  const Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, 3);
  sim::SimAntenna antenna(scene.world, scene.T_world_camera);
  const auto first = agent.assess(frame, antenna, 0);
  CHECK(first.action == Action::Probed);  // empty memory: Unknown is never acted on
  CHECK(first.label == Label::NotTraversable);
  CountingDriver driver;
  const auto second = agent.assess(frame, driver, 1);
  CHECK(second.action == Action::FromMemory);
  CHECK(second.label == Label::NotTraversable);
  CHECK_FALSE(second.plan.has_value());
  CHECK(driver.calls == 0);
  REQUIRE(second.recall.neighbors.size() == 1);
  CHECK(second.recall.neighbors[0].id == *first.learned);
  CHECK(second.recall.confidence == doctest::Approx(1.0f));  // the same frame: distance 0
  CHECK(second.times.total_s >= second.times.recall_s);
}

TEST_CASE("getting stuck corrects the encounter's record in place") {
  const auto camera = small_camera();
  PaperAgent agent = make_agent();
  // Flimsy canes: the antenna passes (Traversable), the robot gets stuck (paper III.D, object B).
  const sim::Scene scene = sim::make_scene(sim::ObjectKind::FlimsyCanes, 21);
  const Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, 21);
  sim::SimAntenna antenna(scene.world, scene.T_world_camera);
  const auto d = agent.assess(frame, antenna, 0);
  REQUIRE(d.action == Action::Probed);
  CHECK(d.label == Label::Traversable);
  sim::SimRobot robot(scene.world, {0, 0, 0}, {});
  for (int i = 0; i < 40 && !robot.stuck(); ++i) robot.step();
  REQUIRE(robot.stuck());
  const StuckReport r = agent.stuck(1);
  REQUIRE(r.relabelled.has_value());
  CHECK(*r.relabelled == *d.learned);
  CHECK_FALSE(r.added.has_value());
  CHECK(agent.memory().size() == 1);
  CHECK(agent.memory().find(*d.learned)->label == Label::NotTraversable);
  // The next encounter with the same object recalls the correction.
  CountingDriver driver;
  const auto again = agent.assess(frame, driver, 2);
  CHECK(again.recall.label == Label::NotTraversable);
}

TEST_CASE("no object in reach: a defined result, nothing learned, no motion") {
  PaperAgent agent = make_agent();
  CountingDriver driver;
  Cloud<float> frame(100, Point3<float>(0, 0.29f, 0.5f));  // all ground
  frame.push_back(Point3<float>::Constant(std::numeric_limits<float>::quiet_NaN()));
  const auto d = agent.assess(frame, driver, 0);
  CHECK(d.action == Action::NoObject);
  CHECK(d.label == Label::Unknown);
  CHECK(d.frame.non_finite == 1);
  CHECK(d.frame.outside == 100);
  CHECK(driver.calls == 0);
  CHECK(agent.memory().empty());
  CHECK_FALSE(agent.stuck().changed());  // nothing assessed, nothing to correct
}

TEST_CASE("the gist gate opens when the robot leaves a shrub for open space") {
  const auto camera = small_camera();
  PaperAgent agent = make_agent();
  const sim::Scene scene = sim::make_scene(sim::ObjectKind::ShrubPatch, 4);
  sim::SimRobot robot(scene.world, {0, 0, 0}, {});
  agent.begin_traversal(camera.render(scene.world, robot.T_world_camera(), 1));
  bool opened = false;
  for (int i = 0; i < 40 && !opened && !robot.stuck(); ++i) {
    robot.step(0.1);
    opened = agent.traverse_step(camera.render(scene.world, robot.T_world_camera(), 2 + i), i).reassess;
  }
  CHECK_FALSE(robot.stuck());
  CHECK(opened);
  CHECK(agent.gate().series().back().difference > agent.gate().settings().rho);
}

TEST_CASE("one read of a frame gives assess and traverse_step what the separate passes give") {
  const auto camera = small_camera();
  const sim::Scene scene = sim::make_scene(sim::ObjectKind::ShrubPatch, 5);
  const Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, 3);
  PaperAgent agent = make_agent(2.0f);  // never skips: every assessment plans and probes
  PaperAgent separate = make_agent(2.0f);
  CountingDriver driver;
  // Nothing looked at yet: reassess has no object.
  CHECK(agent.reassess(driver).action == Action::NoObject);
  CHECK(driver.calls == 0);

  const Decision<float> d = agent.assess(frame, driver);
  const VoxelResult<float> object = separate.perceive(frame);
  const Gist gist = GistMeter<float>().measure(frame);
  CHECK(d.voxels == object.centroids.size());
  CHECK(d.frame.kept == object.counts.kept);
  CHECK(d.gist.voxel_count == gist.voxel_count);
  CHECK(d.gist.point_count == gist.point_count);
  CHECK(d.gist.value == gist.value);
  const std::span<const float> described = separate.describe(object.centroids);
  CHECK(d.descriptor == std::vector<float>(described.begin(), described.end()));

  // Traversal from the decision's gist, then a step on the same frame: no change, and its object stays.
  CHECK(agent.begin_traversal(d.gist).value == gist.value);
  const TraverseStep step = agent.traverse_step(frame, 1);
  CHECK(step.gist.value == gist.value);
  CHECK(step.difference == 0);
  CHECK_FALSE(step.reassess);
  CHECK(step.object_voxels == object.centroids.size());
  // reassess() assesses that object without the frame: the same object and descriptor.
  const Decision<float> again = agent.reassess(driver, 2);
  CHECK(again.action != Action::NoObject);
  CHECK(again.voxels == d.voxels);
  CHECK(again.descriptor == d.descriptor);
  CHECK(again.gist.value == gist.value);
  CHECK(agent.gist(frame).voxel_count == gist.voxel_count);
}

TEST_CASE("the same seeds give the same decisions") {
  const auto camera = small_camera();
  auto run = [&] {
    PaperAgent agent = make_agent();
    std::vector<std::pair<float, int>> out;
    for (const auto& e : sequence(2, 3)) {
      const Outcome o = meet(agent, camera, e, 0);
      out.emplace_back(o.decision.recall.confidence, static_cast<int>(o.decision.label));
      out.emplace_back(float(o.decision.probes()), static_cast<int>(o.decision.action));
    }
    return out;
  };
  CHECK(run() == run());
}

TEST_CASE("settings are validated with the field's name") {
  AgentSettings s;
  s.reach_m = 0;
  CHECK_THROWS_WITH_AS(Agent<>{s}, doctest::Contains("reach_m"), InvalidArgument);
  s.reach_m = 1e20f;  // finite, but its square is not: refused at construction, not at the first frame
  CHECK_THROWS_WITH_AS(Agent<>{s}, doctest::Contains("reach_m^2"), InvalidArgument);
  s = {};
  s.skip_confidence = -1;
  CHECK_THROWS_WITH_AS(Agent<>{s}, doctest::Contains("skip_confidence"), InvalidArgument);
  s = {};
  s.min_object_voxels = 0;
  CHECK_THROWS_WITH_AS(Agent<>{s}, doctest::Contains("min_object_voxels"), InvalidArgument);
}

TEST_CASE("the agent refuses a memory of another descriptor layout, naming both") {
  const LineHistogram<> histogram;
  const DescriptorLayout other = DescriptorLayout::plain(56);
  using HistogramAgent = Agent<LineHistogram<>>;
  CHECK_THROWS_WITH_AS((HistogramAgent(sim::agent_settings(), histogram, Memory<>(other), sim::haptic_planner())),
                       doctest::Contains("plain/v1[56]"), InvalidArgument);
  CHECK_THROWS_WITH_AS((HistogramAgent(sim::agent_settings(), histogram, Memory<>(other), sim::haptic_planner())),
                       doctest::Contains("line_histogram/v1"), InvalidArgument);
  CHECK_NOTHROW(HistogramAgent(sim::agent_settings(), histogram));  // a fresh memory of the descriptor's own layout
  CHECK_THROWS_AS((Agent<>(sim::agent_settings(), LocalGeometry(), Memory<>(histogram.layout()))), InvalidArgument);
}

namespace {
// An AgentMemory whose store fails (a full disk, a failed sync): recalls work, adds throw.
struct FailingMemory {
  Memory<> inner;
  const DescriptorLayout& layout() const { return inner.layout(); }
  Recall recall(std::span<const float> d) const { return inner.recall(d); }
  AddResult add(std::span<const float>, Label, double, Source) {
    throw JournalError("cannot write 'memory.journal': No space left on device");
  }
  void relabel(RecordId id, Label l, double t, Source s) { inner.relabel(id, l, t, s); }
};
static_assert(AgentMemory<FailingMemory>);
}  // namespace

TEST_CASE("a probe whose record cannot be stored keeps its label and says nothing was learned") {
  const auto camera = small_camera();
  const LineHistogram<> histogram;
  FixedThresholdAgent<LineHistogram<>, FailingMemory> agent(sim::agent_settings(kPaperSkip), histogram,
                                                            FailingMemory{Memory<>(histogram.layout())},
                                                            sim::haptic_planner(kPaperAlpha));
  const sim::Scene scene = sim::make_scene(sim::ObjectKind::Rock, 3);
  sim::SimAntenna antenna(scene.world, scene.T_world_camera);
  const auto d = agent.assess(camera.render(scene.world, scene.T_world_camera, 3), antenna, 0);
  CHECK(d.action == Action::Probed);
  CHECK(d.label == Label::NotTraversable);  // the antenna was blocked: that stands
  CHECK_FALSE(d.learned.has_value());
  CHECK(d.learn_error.find("No space left") != std::string::npos);
  CHECK(d.reason.find("nothing learned") != std::string::npos);
}

TEST_CASE("a novel object is probed whatever its vote") {
  const auto camera = small_camera();
  const LineHistogram<> histogram;
  AgentSettings s = sim::agent_settings(0.0f);  // skip on any confidence...
  s.max_novelty = 3.0f;                         // ...unless the object is unlike what the memory holds
  // Three records are enough to measure a spread here (the default waits for eight).
  FixedThresholdAgent<LineHistogram<>> agent(
      s, histogram, Memory<>({.layout = histogram.layout(), .min_fit_records = 3}), sim::haptic_planner(kPaperAlpha));
  for (std::uint64_t seed : {1u, 2u, 3u}) {  // three rocks
    const sim::Scene rock = sim::make_scene(sim::ObjectKind::Rock, seed);
    sim::SimAntenna antenna(rock.world, rock.T_world_camera);
    agent.assess(camera.render(rock.world, rock.T_world_camera, seed), antenna, double(seed));
  }
  REQUIRE(agent.memory().size() >= 1);
  const sim::Scene rock = sim::make_scene(sim::ObjectKind::Rock, 4);
  CountingDriver driver;
  const auto familiar = agent.assess(camera.render(rock.world, rock.T_world_camera, 4), driver, 5);
  const sim::Scene plant = sim::make_scene(sim::ObjectKind::TallPlant, 5);
  sim::SimAntenna antenna(plant.world, plant.T_world_camera);
  const auto novel = agent.assess(camera.render(plant.world, plant.T_world_camera, 5), antenna, 6);
  MESSAGE("novelty of another rock " << familiar.recall.novelty << ", of a tall plant " << novel.recall.novelty);
  CHECK(novel.recall.novelty > familiar.recall.novelty);
  CHECK(novel.recall.novelty > s.max_novelty);
  CHECK(novel.action == Action::Probed);
  CHECK(novel.reason.find("novel") != std::string::npos);
  if (familiar.recall.novelty <= s.max_novelty) CHECK(familiar.action == Action::FromMemory);
}

TEST_CASE("the calibrated memory with the fixed threshold learns from empty: fewer targets, right when it skips") {
  // The recommended descriptor and the calibrated memory, with the thresholds derived for them (the default
  // agent measures its reliability instead: tests/agent/reliability.cpp).
  const auto camera = small_camera();
  FixedThresholdAgent<> agent(sim::agent_settings(), LocalGeometry(), Memory<>(LocalGeometry().layout()),
                              sim::haptic_planner());
  std::vector<sim::ObjectKind> kinds(sim::kDataSet1.begin(), sim::kDataSet1.end());
  for (auto k : sim::kExtraKinds) kinds.push_back(k);
  constexpr int kRounds = 6;
  std::vector<double> targets(kRounds, 0.0);
  int skipped = 0, skipped_right = 0, total = 0;
  for (int r = 0; r < kRounds; ++r)
    for (const sim::ObjectKind kind : kinds) {
      const std::uint64_t seed = 100 * static_cast<std::uint64_t>(r) + static_cast<std::uint64_t>(kind);
      const sim::Scene scene = sim::make_scene_view(kind, seed, 1);
      sim::SimAntenna antenna(scene.world, scene.T_world_camera);
      const auto d = agent.assess(camera.render(scene.world, scene.T_world_camera, seed), antenna, double(total++));
      if (d.action == Action::NoObject) continue;
      targets[static_cast<std::size_t>(r)] += d.plan ? double(d.plan->targets.size()) : 0.0;
      if (d.action == Action::FromMemory) {
        ++skipped;
        skipped_right += (d.label == Label::Traversable) == scene.object.traversable;
      }
    }
  for (int r = 0; r < kRounds; ++r)
    MESSAGE("round " << r << ": " << targets[static_cast<std::size_t>(r)] << " targets");
  MESSAGE(skipped << " decisions from memory, " << skipped_right << " right");
  CHECK(targets[3] + targets[4] + targets[5] < 0.8 * (targets[0] + targets[1] + targets[2]));
  CHECK(skipped >= 10);
  CHECK(skipped_right >= 0.9 * skipped);
}
