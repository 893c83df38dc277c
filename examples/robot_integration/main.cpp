// A robot project meets feeler: its own frame type and antenna driver, a real Kinect frame, the Agent
// with a memory kept on disk, one assessment, then the mission runner for a few steps.
// Usage: feeler_robot_integration [frame.pcd]  (default: the real frame in ../shared/data/rgbd/)
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>  // getpid: a temporary directory of its own

#include <feeler/agent.hpp>
#include <feeler/io.hpp>
#include <feeler/memory/persistent_memory.hpp>

#include "fake_base.hpp"
#include "robot_types.hpp"
#include "rod_driver.hpp"

#ifndef ROBOT_FRAME
#define ROBOT_FRAME ""
#endif

namespace {

robot::DepthFrame frame_from(const std::string& path) {  // what the robot's camera driver would hand over
  robot::DepthFrame frame;
  for (const auto& p : feeler::io::read_pcd(path).points) frame.points.push_back({p.x(), p.y(), p.z(), 0});
  return frame;
}

void print(const feeler::Decision<float>& d) {
  std::printf("decision: %s, %s (%s)\n", to_string(d.action), to_string(d.label), d.reason.c_str());
  std::printf("  %zu object voxels from %zu points in reach, nearest %.2f m ahead, %zu antenna moves, %.1f ms\n",
              d.voxels, d.frame.kept, double(d.nearest_m), d.probes(), d.times.total_s * 1e3);
  // Does the frame fit the geometry in AgentSettings? When not, the agent never acts from memory.
  std::printf("  scene %s: ground %s%s%s\n", d.scene.verified ? "verified" : "unverified", to_string(d.scene.ground),
              d.scene.reason.empty() ? "" : "; ", d.scene.reason.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : ROBOT_FRAME;
  if (path.empty() || !std::filesystem::exists(path)) {
    std::printf("skipped: no depth frame at '%s' (the real frames live in ../shared/data/rgbd/)\n", path.c_str());
    return 77;
  }
  const robot::DepthFrame frame = frame_from(path);

  // The memory lives in a journal on disk: a restarted robot keeps what it learned.
  const auto dir = std::filesystem::temp_directory_path() / ("robot_integration_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  using Memory = feeler::PersistentMemory<>;
  const feeler::RecommendedDescriptor descriptor;
  Memory memory = Memory::open((dir / "memory.journal").string(), {.memory = {.layout = descriptor.layout()}});

  feeler::AgentSettings settings;  // the camera 0.3 m above flat ground, the antenna joint 10 cm below it
  settings.T_antenna_camera = feeler::Isometry3<float>(Eigen::Translation3f(0, -0.1f, 0));
  feeler::Agent<feeler::RecommendedDescriptor, Memory> agent(settings, descriptor, std::move(memory));
  robot::RodDriver antenna(/*contact_at_m=*/1.5);  // beyond the 1 m reach: the rod meets nothing firm

  const feeler::Decision<float> d = agent.assess(frame, antenna, frame.stamp_s);
  print(d);

  // The loop a robot runs: assess, drive up to the object, traverse behind the gist gate.
  robot::FakeBase base;
  robot::ReplayCamera camera{&frame};
  feeler::MissionRunner<> runner({.goal_m = 0.2});
  const feeler::MissionReport r = runner.run(agent, base, camera, antenna);
  std::printf("mission: %s after %zu steps (%s); the memory holds %zu records\n", to_string(r.outcome), r.steps,
              r.reason.c_str(), agent.memory().size());
  std::filesystem::remove_all(dir);
}
