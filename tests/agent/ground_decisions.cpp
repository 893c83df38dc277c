// Decisions on a slope and under a pitched camera: a memory learned on flat ground judges the objects of
// data set 1 from depth alone on 10-15 degree slopes and with a camera pitched 10 degrees. With the ground
// estimated per frame the recalled labels stay as right as on flat ground; with the fixed level ground the
// rising ground enters the crop as object.
#include <doctest/doctest.h>

#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

#include "feeler/agent.hpp"
#include "feeler/sim.hpp"
#include "support/sim_fixtures.hpp"

using namespace feeler;
using feeler::test::kDeg;
using feeler::test::small_camera;

namespace {

AgentSettings settings(bool estimate_ground, float skip) {
  AgentSettings s = sim::agent_settings(skip);
  s.estimate_ground = estimate_ground;
  s.max_novelty = INFINITY;  // judge every object from memory: the test is about the descriptor's input
  // (the fixed threshold: 2 never skips, 0 always does)
  return s;
}

struct Learned {
  std::vector<float> descriptor;
  Label label;
};

// Probes every kind of data set 1 on flat ground for five seeds: 45 records with the antenna's labels (with
// three seeds, 27 records, one object's recall decided the checks below for the recommended descriptor).
std::vector<Learned> learned_on_flat_ground(const sim::DepthCamera& camera) {
  std::vector<Learned> out;
  FixedThresholdAgent<> agent(settings(false, 2.0f), RecommendedDescriptor{},
                              Memory<>(RecommendedDescriptor{}.layout()), sim::haptic_planner());
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    for (sim::ObjectKind kind : sim::kDataSet1) {
      const sim::Scene scene = sim::make_scene(kind, seed);
      sim::SimAntenna antenna(scene.world, scene.T_world_camera);
      const Decision<float> d = agent.assess(camera.render(scene.world, scene.T_world_camera, seed), antenna);
      if (d.learned) out.push_back({d.descriptor, d.label});
    }
  return out;
}

Memory<> memory_of(const std::vector<Learned>& learned) {
  Memory<> m(RecommendedDescriptor{}.layout());
  for (const Learned& r : learned) m.add(std::span<const float>(r.descriptor), r.label, 0, Source::Probe);
  return m;
}

// How many of data set 1's 18 objects (seeds 11, 12) are labelled right from memory, on the given ground.
int right_from_memory(const std::vector<Learned>& memory, const sim::DepthCamera& camera, bool estimate_ground,
                      double slope, double pitch) {
  int right = 0;
  for (std::uint64_t seed = 11; seed <= 12; ++seed)
    for (sim::ObjectKind kind : sim::kDataSet1) {
      FixedThresholdAgent<> judge(settings(estimate_ground, 0.0f), RecommendedDescriptor{}, memory_of(memory),
                                  sim::haptic_planner());
      sim::SceneSettings ss;
      ss.ground_slope_rad = slope * kDeg;
      ss.camera_pitch_rad = pitch * kDeg;
      const sim::Scene scene = sim::make_scene(kind, seed, sim::Backdrop::Open, ss);
      sim::SimAntenna antenna(scene.world, scene.T_world_camera);
      const Decision<float> d = judge.assess(camera.render(scene.world, scene.T_world_camera, seed), antenna);
      CHECK(d.action != Action::Probed);  // from memory only
      right += d.label == (sim::is_traversable(kind) ? Label::Traversable : Label::NotTraversable);
    }
  return right;
}

}  // namespace

TEST_CASE("ground decisions: slopes and a pitched camera, fixed against estimated ground") {
  const sim::DepthCamera camera = small_camera();
  const std::vector<Learned> memory = learned_on_flat_ground(camera);
  REQUIRE(memory.size() >= 35);  // a few encounters plan no target above the cutoff: nothing learned
  const int flat = right_from_memory(memory, camera, false, 0, 0);
  CHECK(right_from_memory(memory, camera, true, 0, 0) == flat);  // on flat ground the estimate changes nothing
  for (const auto& angles : {std::pair{5.0, 0.0}, std::pair{10.0, 0.0}, std::pair{15.0, 0.0}, std::pair{0.0, 10.0}}) {
    const double slope = angles.first, pitch = angles.second;  // locals: CAPTURE cannot take structured bindings
    const int fixed = right_from_memory(memory, camera, false, slope, pitch);
    const int estimated = right_from_memory(memory, camera, true, slope, pitch);
    CAPTURE(slope);
    CAPTURE(pitch);
    MESSAGE("right of 18: flat " << flat << ", fixed ground " << fixed << ", estimated ground " << estimated);
    // Counts, not shares: 13/18 >= 15/18 - 2/18 failed in floating point when exactly two more were wrong.
    CHECK(estimated >= flat - 2);  // at most two more of the 18 wrong than on flat ground
    if (slope >= 10 || pitch > 0) CHECK(fixed <= estimated - 4);  // the fixed ground fails where it is wrong
  }
}
