// The scene check (agent/scene_check.hpp): frames that do not fit the agent's geometry are unverified (both real
// table-top frames, a ground that is not there, a wall filling the view, a pitched camera over the fixed level
// ground, a thicket all around the reach), the demo's flat-ground frames are verified, and the agent never acts
// from memory on an unverified one.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>

#include "feeler/agent.hpp"
#include "feeler/io.hpp"
#include "feeler/sim.hpp"

using namespace feeler;

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180;

struct NoAntenna {  // the verdict comes before any probe; a probe here is a fault, never a label
  MoveResult move_to(const JointTarget&) { return MoveResult::fault("no antenna in this test"); }
};

Decision<float> assess(const Cloud<float>& frame, bool estimate_ground = false) {
  AgentSettings s = sim::agent_settings();
  s.estimate_ground = estimate_ground;
  Agent<> agent(s);
  NoAntenna antenna;
  return agent.assess(frame, antenna);
}

Cloud<float> render(sim::ObjectKind kind, std::uint64_t seed, sim::Backdrop backdrop = sim::Backdrop::Open,
                    const sim::SceneSettings& ss = {}) {
  const sim::Scene scene = sim::make_scene(kind, seed, backdrop, ss);
  return sim::DepthCamera().render(scene.world, scene.T_world_camera, seed * 7919 + 1);  // the demo's noise seeds
}

}  // namespace

TEST_CASE("scene check: both real table-top frames are unverified, with the fixed ground and with its estimate") {
  for (const char* name : {"kinect_milk_cartoon.pcd", "kinect_grabber_frame.pcd"}) {
    const std::string path = std::string(FEELER_SHARED_DIR) + "/data/rgbd/" + name;
    if (!std::filesystem::exists(path)) {
      MESSAGE("skipped: " << path << " not found");
      continue;
    }
    const Cloud<float> frame = io::read_pcd(path).points;
    CAPTURE(name);
    const Decision<float> fixed = assess(frame);
    CHECK_FALSE(fixed.scene.verified);
    CHECK(fixed.scene.ground == GroundCheck::NotSeen);
    CHECK(fixed.scene.reason.find("the fixed ground is not seen") == 0);
    const Decision<float> estimated = assess(frame, true);
    CHECK_FALSE(estimated.scene.verified);
    CHECK(estimated.scene.ground == GroundCheck::FellBack);
    CHECK(estimated.scene.reason.find("fell back to the prior") != std::string::npos);
  }
}

TEST_CASE("scene check: no ground, a wall filling the view and a pitched camera without the estimate") {
  Cloud<float> no_ground;  // the shrub's frame without its ground (a ledge, a table's edge): nothing at y >= 0.25
  for (const auto& p : render(sim::ObjectKind::Shrub, 1))
    if (!(p.y() >= 0.25f)) no_ground.push_back(p);
  const Decision<float> a = assess(no_ground);
  CHECK_FALSE(a.scene.verified);
  CHECK(a.scene.ground == GroundCheck::NotSeen);
  CHECK(a.scene.on_ground < 50);

  sim::SceneSettings near;  // a wide high wall 0.45 m ahead: a level camera 0.3 m up first sees the ground at 0.76 m
  near.front_min_m = 0.45, near.front_max_m = 0.451, near.wall_width_m = 6, near.wall_height_m = 3;
  const Decision<float> b = assess(render(sim::ObjectKind::Wall, 1, sim::Backdrop::Open, near));
  CHECK_FALSE(b.scene.verified);
  CHECK(b.scene.ground == GroundCheck::NotSeen);

  for (double pitch_deg : {5.0, 10.0, 15.0}) {
    CAPTURE(pitch_deg);
    sim::SceneSettings pitched;
    pitched.camera_pitch_rad = pitch_deg * kDegree;
    const Cloud<float> frame = render(sim::ObjectKind::Shrub, 1, sim::Backdrop::Open, pitched);
    const Decision<float> fixed = assess(frame);
    CHECK_FALSE(fixed.scene.verified);
    CHECK(fixed.scene.ground == GroundCheck::NotSeen);
    const Decision<float> estimated = assess(frame, true);  // the estimate finds the pitched ground
    CHECK(estimated.scene.verified);
    CHECK(estimated.scene.ground == GroundCheck::Estimated);
  }
}

TEST_CASE("scene check: an object all around the reach fills it (a thicket), though the ground is seen") {
  Cloud<float> frame;
  for (float z = 0.5f; z <= 3.0f; z += 0.01f)  // level ground 0.3 m under the camera
    for (float x = -1.5f; x <= 1.5f; x += 0.01f) frame.emplace_back(x, 0.3f, z);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.3f, 1.3f);
  for (int i = 0; i < 400000; ++i) {  // stems and leaves everywhere ahead up to 1.3 m from the antenna's joint
    const Point3<float> p(u(rng), 0.28f - 0.9f * (u(rng) + 1.3f) / 2.6f, 0.4f + (u(rng) + 1.3f) / 2.6f * 1.2f);
    frame.push_back(p);
  }
  const Decision<float> d = assess(frame);
  CHECK(d.scene.ground == GroundCheck::Confirmed);
  CHECK(d.scene.fills_reach);
  CHECK_FALSE(d.scene.verified);
  CHECK(d.scene.reason.find("the object fills the reach") == 0);
}

TEST_CASE("scene check: the demo's flat-ground frames are verified, but for two walls that hide the ground") {
  // Every kind the demo assesses (data sets 1 and 2, Fig. 11), its first ten instances, in the open and before a
  // wall. Walls 1 and 4 stand so near that the camera sees no ground before them: the points on the fixed plane
  // are the bottom row of the image across the wall's foot, a line rather than a surface (docs/decisions.md).
#ifdef FEELER_TEST_SANITIZER_PASS  // memory errors follow the code path, which every frame shares: seeds 1-4 there
  constexpr std::uint64_t instances = 4;
#else
  constexpr std::uint64_t instances = 10;
#endif
  int verified = 0, total = 0;
  for (int k = int(sim::ObjectKind::Wall); k <= int(sim::ObjectKind::Twigs); ++k)
    for (std::uint64_t seed = 1; seed <= instances; ++seed)
      for (sim::Backdrop backdrop : {sim::Backdrop::Open, sim::Backdrop::Wall}) {
        const auto kind = sim::ObjectKind(k);
        const Decision<float> d = assess(render(kind, seed, backdrop));
        CAPTURE(sim::to_string(kind));
        CAPTURE(seed);
        const bool hidden = kind == sim::ObjectKind::Wall && (seed == 1 || seed == 4);
        CHECK(d.scene.verified == !hidden);
        if (hidden) CHECK(d.scene.reason.find("form a line") != std::string::npos);
        verified += d.scene.verified, ++total;
      }
  CHECK(verified == total - 4);
}

TEST_CASE("scene check: the agent never acts from memory on an unverified scene, and says why") {
  AgentSettings s = sim::agent_settings(0.0f);  // skip at any confidence and never novel: every verified recall
  s.max_novelty = INFINITY;                     // acts from memory
  // The paper's rule (a fixed threshold): memory acts as soon as it recalls, so only the scene check stops it.
  FixedThresholdAgent<> agent(s, RecommendedDescriptor{}, Memory<>(RecommendedDescriptor{}.layout()),
                              sim::haptic_planner());
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {  // learn the shrub and the rock by touch on flat ground
    for (sim::ObjectKind kind : {sim::ObjectKind::Shrub, sim::ObjectKind::Rock}) {
      const sim::Scene scene = sim::make_scene(kind, seed);
      sim::SimAntenna antenna(scene.world, scene.T_world_camera);
      agent.assess(sim::DepthCamera().render(scene.world, scene.T_world_camera, seed), antenna);
    }
  }
  const sim::Scene flat = sim::make_scene(sim::ObjectKind::Shrub, 5);
  sim::SimAntenna flat_antenna(flat.world, flat.T_world_camera);
  const Decision<float> known =
      agent.assess(sim::DepthCamera().render(flat.world, flat.T_world_camera, 5), flat_antenna);
  REQUIRE(known.scene.verified);
  CHECK(known.action == Action::FromMemory);

  sim::SceneSettings pitched;
  pitched.camera_pitch_rad = 10 * kDegree;
  const sim::Scene tilted = sim::make_scene(sim::ObjectKind::Shrub, 5, sim::Backdrop::Open, pitched);
  sim::SimAntenna antenna(tilted.world, tilted.T_world_camera);
  const Cloud<float> frame = sim::DepthCamera().render(tilted.world, tilted.T_world_camera, 5);
  const Decision<float> d = agent.assess(frame, antenna);
  CHECK_FALSE(d.scene.verified);
  CHECK(d.recall.label != Label::Unknown);  // memory had an answer ...
  CHECK(d.action != Action::FromMemory);    // ... and the agent did not act on it
  CHECK(d.reason.find("scene unverified: the fixed ground is not seen") != std::string::npos);
}

TEST_CASE("scene check: on an unverified scene memory's confidence does not shorten the probe") {
  // The real table-top frame assessed twice: the second recall finds the first probe's record with full
  // confidence. Planned with it, the cutoff would be 1 and the plan empty (undecided); planned as with no recall,
  // the cutoff is the score floor and the agent probes again.
  const std::string path = std::string(FEELER_SHARED_DIR) + "/data/rgbd/kinect_grabber_frame.pcd";
  if (!std::filesystem::exists(path)) {
    MESSAGE("skipped: " << path << " not found");
    return;
  }
  const Cloud<float> frame = io::read_pcd(path).points;
  // The paper's rule: with a recall of full confidence it would plan with cutoff 1, so only the scene check
  // makes the plan full.
  FixedThresholdAgent<> agent(sim::agent_settings(), RecommendedDescriptor{},
                              Memory<>(RecommendedDescriptor{}.layout()), sim::haptic_planner());
  struct Soft {  // nothing firm: every move reached
    MoveResult move_to(const JointTarget&) { return MoveResult::reached(); }
  } rod;
  REQUIRE(agent.assess(frame, rod).learned.has_value());
  const Decision<float> again = agent.assess(frame, rod);
  CHECK_FALSE(again.scene.verified);
  CHECK(again.recall.confidence > 0.9f);
  CHECK(again.action == Action::Probed);
  REQUIRE(again.plan.has_value());
  CHECK(again.plan->cutoff == doctest::Approx(sim::planner_settings().score_floor));
}

TEST_CASE("scene check: settings are validated, and disabled it verifies every scene") {
  CHECK_THROWS_AS(SceneChecker<float>({.on_ground_m = 0}), InvalidArgument);
  CHECK_THROWS_AS(SceneChecker<float>({.max_filled_share = 0}), InvalidArgument);
  CHECK_THROWS_AS(SceneChecker<float>({.cell_rad = 0.001}), InvalidArgument);
  AgentSettings s = sim::agent_settings();
  s.scene_check.enabled = false;
  Agent<> agent(s);
  NoAntenna antenna;
  Cloud<float> nothing_on_the_ground{{0, 0, 1}, {0.1f, 0, 1}};
  CHECK(agent.assess(nothing_on_the_ground, antenna).scene.verified);
}
