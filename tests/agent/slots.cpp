// The agent's slots without the simulator: a hand-made frame, planners that record which overload the agent
// called (the ground overload exactly when the planner declares takes_ground), and what a caller may change
// in a constructed agent.
#include <doctest/doctest.h>

#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "feeler/agent/agent.hpp"

using namespace feeler;

namespace {

// An 11 x 11 patch of points 1 cm apart, 0.5 m ahead of the camera and 0.3 m above the default ground: 121
// voxels in reach, an object for the agent.
Cloud<float> patch_frame() {
  Cloud<float> frame;
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j) frame.emplace_back(0.01f * float(i) + 0.005f, 0.01f * float(j) + 0.005f, 0.5f);
  return frame;
}

struct StillDriver {
  MoveResult move_to(const JointTarget&) { return MoveResult::reached(); }
};

struct Calls {
  int with_ground = 0, without_ground = 0;
  GroundPlane<float> ground{};
};

// Both overloads, returning empty plans (nothing to execute); `TakesGround` is what it declares.
template <bool TakesGround>
struct RecordingPlanner {
  static constexpr bool takes_ground = TakesGround;
  Calls* calls = nullptr;
  Plan<float> plan(const Cloud<float>&, const Isometry3<float>&, float) const {
    ++calls->without_ground;
    return {};
  }
  Plan<float> plan(const Cloud<float>&, const Isometry3<float>&, const GroundPlane<float>& g, float) const {
    ++calls->with_ground;
    calls->ground = g;
    return {};
  }
};

// The overload without ground alone, declaring nothing.
struct LevelPlanner {
  Calls* calls = nullptr;
  Plan<float> plan(const Cloud<float>&, const Isometry3<float>&, float) const {
    ++calls->without_ground;
    return {};
  }
};

struct Count {  // a one-value descriptor: the point count
  DescriptorLayout layout_ = DescriptorLayout::plain(1);
  const DescriptorLayout& layout() const { return layout_; }
  template <PointCloud C>
  void describe(const C& cloud, std::span<float> out) const {
    out[0] = static_cast<float>(feeler::size(cloud));
  }
};

template <class P>
Calls assess_once(AgentSettings settings = {}) {
  Calls calls;
  const DescriptorLayout layout = DescriptorLayout::plain(1);
  Agent<Count, Memory<>, P> agent(settings, Count{}, Memory<>(layout), P{&calls});
  StillDriver driver;
  const Decision<float> d = agent.assess(patch_frame(), driver);
  CHECK(d.plan.has_value());
  return calls;
}

}  // namespace

TEST_CASE("the agent calls a planner's ground overload exactly when the planner declares takes_ground") {
  static_assert(planner_takes_ground_v<HapticPlanner<float>>);
  static_assert(planner_takes_ground_v<RecordingPlanner<true>> && !planner_takes_ground_v<RecordingPlanner<false>>);
  static_assert(!planner_takes_ground_v<LevelPlanner>);

  AgentSettings s;
  s.ground_y_m = 0.25f;
  const Calls declared = assess_once<RecordingPlanner<true>>(s);
  CHECK(declared.with_ground == 1);
  CHECK(declared.without_ground == 0);
  CHECK(declared.ground.offset_m == 0.25f);  // the agent's ground, not the planner's own
  CHECK(declared.ground.up == Point3<float>(0, -1, 0));

  // Declared false: the agent ignores the ground overload it could call.
  const Calls declined = assess_once<RecordingPlanner<false>>(s);
  CHECK(declined.with_ground == 0);
  CHECK(declined.without_ground == 1);

  const Calls level = assess_once<LevelPlanner>(s);
  CHECK(level.without_ground == 1);
}

TEST_CASE("the agent's slots are read-only from outside: a filled memory goes in through the constructor") {
  using A = Agent<Count, Memory<>, LevelPlanner>;
  static_assert(std::is_const_v<std::remove_reference_t<decltype(std::declval<A&>().memory())>>);
  static_assert(std::is_const_v<std::remove_reference_t<decltype(std::declval<A&>().descriptor())>>);

  Memory<> filled(DescriptorLayout::plain(1));
  filled.add(std::vector<float>{5.0f}, Label::Traversable, 0);
  Calls calls;
  A agent(AgentSettings{}, Count{}, std::move(filled), LevelPlanner{&calls});
  CHECK(agent.memory().size() == 1);
  CHECK(agent.memory().layout().id() == agent.descriptor().layout().id());
  CHECK(agent.planner().calls == &calls);
  // The agent still changes its own memory: an assessment without a probe adds nothing, being stuck adds one
  // (assigning a memory through the accessor: tests/compile_fail/reject_agent_assign_through_accessor.cpp).
  StillDriver driver;
  agent.assess(patch_frame(), driver);
  CHECK(agent.memory().size() == 1);
  CHECK(agent.stuck(1.0).added.has_value());
  CHECK(agent.memory().size() == 2);
  // A label from elsewhere goes in through learn(), as an add of the memory's own dimension.
  const AddResult taught = agent.learn(std::vector<float>{7.0f}, Label::NotTraversable, 2.0);
  CHECK(agent.memory().find(taught.id)->provenance.source == Source::External);
  CHECK_THROWS_AS(agent.learn(std::vector<float>{7.0f, 1.0f}, Label::NotTraversable, 2.0), InvalidArgument);
  CHECK(agent.memory().size() == 3);
}

namespace {

struct PolicyCalls {
  int descriptor_with = 0, descriptor_without = 0, planner_with = 0, planner_without = 0;
  std::size_t workers = 0;  // of the last policy a slot was given
};

// Both describe overloads; `Declared` is what it says about takes_execution.
template <bool Declared>
struct PolicyCount {
  static constexpr bool takes_execution = Declared;
  DescriptorLayout layout_ = DescriptorLayout::plain(1);
  PolicyCalls* calls = nullptr;
  const DescriptorLayout& layout() const { return layout_; }
  template <PointCloud C>
  void describe(const C& cloud, std::span<float> out) const {
    ++calls->descriptor_without;
    out[0] = static_cast<float>(feeler::size(cloud));
  }
  template <PointCloud C, ExecutionPolicy E>
  void describe(const C& cloud, std::span<float> out, const E& exec) const {
    ++calls->descriptor_with;
    calls->workers = exec.workers();
    out[0] = static_cast<float>(feeler::size(cloud));
  }
};

// A planner without ground, with and without a policy; `Declared` as above.
template <bool Declared>
struct PolicyPlanner {
  static constexpr bool takes_execution = Declared;
  PolicyCalls* calls = nullptr;
  Plan<float> plan(const Cloud<float>&, const Isometry3<float>&, float) const {
    ++calls->planner_without;
    return {};
  }
  template <ExecutionPolicy E>
  Plan<float> plan(const Cloud<float>&, const Isometry3<float>&, float, const E& exec) const {
    ++calls->planner_with;
    calls->workers = exec.workers();
    return {};
  }
};

template <bool Declared>
PolicyCalls assess_with_policy(std::size_t threads) {
  PolicyCalls calls;
  AgentSettings s;
  s.execution = Threads{threads};
  Agent<PolicyCount<Declared>, Memory<>, PolicyPlanner<Declared>> agent(
      s, PolicyCount<Declared>{DescriptorLayout::plain(1), &calls}, Memory<>(DescriptorLayout::plain(1)),
      PolicyPlanner<Declared>{&calls});
  StillDriver driver;
  CHECK(agent.assess(patch_frame(), driver).plan.has_value());
  return calls;
}

}  // namespace

TEST_CASE("the agent hands its execution policy to a slot exactly when the slot declares takes_execution") {
  static_assert(descriptor_takes_execution_v<LocalGeometry> && planner_takes_execution_v<HapticPlanner<float>>);
  static_assert(descriptor_takes_execution_v<PolicyCount<true>> && !descriptor_takes_execution_v<PolicyCount<false>>);
  static_assert(!descriptor_takes_execution_v<Count> && !planner_takes_execution_v<LevelPlanner>);
  static_assert(planner_takes_execution_v<PolicyPlanner<true>> && !planner_takes_execution_v<PolicyPlanner<false>>);

  const PolicyCalls declared = assess_with_policy<true>(3);
  CHECK(declared.descriptor_with == 1);
  CHECK(declared.descriptor_without == 0);
  CHECK(declared.planner_with == 1);  // the overload without ground, since the planner does not take it
  CHECK(declared.planner_without == 0);
  CHECK(declared.workers == 3);  // AgentSettings::execution

  // Declared false: the agent ignores the policy overloads it could call.
  const PolicyCalls declined = assess_with_policy<false>(3);
  CHECK(declined.descriptor_with == 0);
  CHECK(declined.descriptor_without == 1);
  CHECK(declined.planner_with == 0);
  CHECK(declined.planner_without == 1);
}
