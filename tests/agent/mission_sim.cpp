// The mission runner on a simulated robot (sim/mission_rig.hpp): the base slips in dense canes while
// its wheels keep turning, the camera reads frames as it goes, and the antenna moves with it.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>

#include "feeler/agent.hpp"
#include "feeler/sim.hpp"
#include "support/sim_fixtures.hpp"

using namespace feeler;
using feeler::test::small_camera;

namespace {

MissionReport run_mission(Agent<>& agent, sim::ObjectKind kind, sim::Backdrop backdrop, std::uint64_t seed,
                          double* wheel_odometry_m = nullptr) {
  const sim::Scene scene = sim::make_scene(kind, seed, backdrop);
  const sim::DepthCamera camera = small_camera();
  sim::MissionRig rig(scene.world, camera, {}, seed);
  MissionRunner runner({.goal_m = 2.0});
  MissionReport r = runner.run(agent, rig.base(), rig.camera(), rig.antenna());
  if (wheel_odometry_m) *wheel_odometry_m = rig.base().wheel_odometry_m();
  return r;
}

Agent<> fresh_agent() {
  return Agent<>(sim::agent_settings(), RecommendedDescriptor{}, Memory<>(RecommendedDescriptor{}.layout()),
                 sim::haptic_planner());
}

bool verified_traversable(const MissionEvent& e) {
  const bool assessed = e.kind == MissionEvent::Kind::Assess || e.kind == MissionEvent::Kind::Reassess;
  return !assessed || e.label == Label::Traversable || e.action == Action::NoObject;  // open ground ahead
}

}  // namespace

// Two seeds each (object instance, placement, frames' and odometry's noise); eight seeds were looked at by hand.
TEST_CASE("mission in simulation: through a shrub patch, with new verifications when the gate opens") {
  for (std::uint64_t seed : {1, 3}) {
    Agent<> agent = fresh_agent();
    const MissionReport r = run_mission(agent, sim::ObjectKind::ShrubPatch, sim::Backdrop::Open, seed);
    CAPTURE(seed);
    CHECK(r.outcome == MissionOutcome::Completed);
    CHECK(r.measured_m >= 2.0);
    // The gate starts at the patch's near side. Whether it opens on leaving the patch is Table III's question
    // (the change is about rho there; the demo counts it); it used to open on the approach, before the patch.
    CHECK(r.trace.at(1).kind == MissionEvent::Kind::Approach);
    for (const MissionEvent& e : r.trace) CHECK(verified_traversable(e));
    CHECK(r.trace.front().action == Action::Probed);  // an empty memory: the first encounter is probed
  }
}

// Paper II.G: "a scene's reference gist is computed before the robot starts traversing the object". With exact
// odometry the measured progress is the true one, so where the reference was read can be checked against the scene.
TEST_CASE("mission in simulation: the gate starts at the object's near side, not where the robot assessed") {
  for (std::uint64_t seed : {1, 2, 3}) {
    for (sim::ObjectKind kind : {sim::ObjectKind::ShrubPatch, sim::ObjectKind::Twigs}) {
      const sim::Scene scene = sim::make_scene(kind, seed);
      const sim::DepthCamera camera = small_camera();
      sim::MissionRig rig(scene.world, camera, {}, seed, {.progress_noise_m = 0});
      Agent<> agent = fresh_agent();
      const MissionReport r = MissionRunner({.goal_m = 1.0}).run(agent, rig.base(), rig.camera(), rig.antenna());
      CAPTURE(seed);
      CAPTURE(to_string(kind));
      std::size_t ref = 0;
      while (ref < r.trace.size() && r.trace[ref].kind != MissionEvent::Kind::Reference) ++ref;
      REQUIRE(ref < r.trace.size());
      for (std::size_t i = 1; i < ref; ++i) CHECK(r.trace[i].kind == MissionEvent::Kind::Approach);  // no gate
      const double near_z = scene.object.bounds().min.z();       // the camera starts at z = 0, heading +z
      CHECK(std::abs(r.trace[ref].measured_m - near_z) < 0.03);  // the nearest voxel seen, not the box's corner
      CHECK(r.trace[ref].measured_m > 0.5);                      // the assessment stood 0.6-0.75 m short
    }
  }
}

TEST_CASE("mission in simulation: a wall behind the patch turns the robot back before it reaches the wall") {
  for (std::uint64_t seed : {1, 3}) {
    Agent<> agent = fresh_agent();
    const sim::Scene scene = sim::make_scene(sim::ObjectKind::ShrubPatch, seed, sim::Backdrop::Wall);
    const double wall_z = scene.object.bounds().max.z() + sim::SceneSettings{}.wall_gap_m;
    double wheels = 0;
    const MissionReport r = run_mission(agent, sim::ObjectKind::ShrubPatch, sim::Backdrop::Wall, seed, &wheels);
    CAPTURE(seed);
    CHECK(r.outcome == MissionOutcome::TurnedBack);
    CHECK(r.assessments >= 2);
    CHECK(r.trace.back().kind == MissionEvent::Kind::Reassess);
    CHECK(r.trace.back().label == Label::NotTraversable);
    CHECK(r.trace.back().action == Action::Probed);
    CHECK(wheels < wall_z);  // it stopped short of the wall (nothing else blocks the robot here)
  }
}

TEST_CASE("mission in simulation: stuck in flimsy canes: the wheels kept counting, the record is relabelled") {
  for (std::uint64_t seed : {1, 3}) {
    Agent<> agent = fresh_agent();
    double wheels = 0;
    const MissionReport r = run_mission(agent, sim::ObjectKind::FlimsyCanes, sim::Backdrop::Open, seed, &wheels);
    CAPTURE(seed);
    REQUIRE(r.outcome == MissionOutcome::Stuck);
    CHECK(wheels > r.measured_m + 0.1);  // the last window's commands went nowhere
    const MissionEvent& last = r.trace.back();
    CHECK(last.kind == MissionEvent::Kind::Stuck);
    CHECK(last.window.stuck);
    REQUIRE(last.relabel.relabelled);  // the last verification's record, probed traversable, is corrected
    const auto record = agent.memory().find(*last.relabel.relabelled);
    REQUIRE(record);
    CHECK(record->label == Label::NotTraversable);
    for (std::size_t i = 0; i + 1 < r.trace.size(); ++i) CHECK(verified_traversable(r.trace[i]));
  }
}

TEST_CASE("mission in simulation: a rock is probed once and the robot turns back without moving") {
  Agent<> agent = fresh_agent();
  double wheels = 0;
  const MissionReport r = run_mission(agent, sim::ObjectKind::Rock, sim::Backdrop::Open, 3, &wheels);
  CHECK(r.outcome == MissionOutcome::TurnedBack);
  CHECK(r.steps == 0);
  CHECK(wheels == 0);
  CHECK(r.trace.size() == 1);
  CHECK(agent.memory().count(Label::NotTraversable) == 1);
}
