// Swapping one of the agent's policies is one line: another descriptor, metric, index, or a bounded
// memory. Each agent meets the same simulated encounters; the output compares them.
#include <cstdio>
#include <limits>

#include "feeler/agent.hpp"
#include "feeler/descriptor.hpp"
#include "feeler/memory/kdtree_index.hpp"
#include "feeler/memory/metrics.hpp"
#include "feeler/sim.hpp"

using namespace feeler;

namespace {

// Three rounds over data set 1: right decisions, antenna moves, records kept.
template <class AgentT>
void run(const char* name, AgentT agent) {
  const sim::DepthCamera camera(
      {.width_px = 320, .height_px = 240, .fx_px = 262.5, .fy_px = 262.5, .cx_px = 159.5, .cy_px = 119.5});
  int right = 0, moves = 0, total = 0;
  for (std::uint64_t round = 0; round < 3; ++round) {
    for (const sim::ObjectKind kind : sim::kDataSet1) {
      const sim::Scene scene = sim::make_scene(kind, 100 * round + static_cast<std::uint64_t>(kind));
      const Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, round);
      sim::SimAntenna antenna(scene.world, scene.T_world_camera);
      const auto d = agent.assess(frame, antenna, double(total));
      right += (d.label == Label::Traversable) == scene.object.traversable;
      moves += int(d.probes());
      ++total;
    }
  }
  std::printf("%-34s %2d/%d right, %3d antenna moves, %zu records\n", name, right, total, moves, agent.memory().size());
}

}  // namespace

int main() {
  const LocalGeometry geometry;  // the recommended descriptor
  const DescriptorLayout& layout = geometry.layout();
  // The library's defaults: local geometry, scaled L1, similarity relative to the memory's spread, brute force.
  run("default (local geometry, scaled L1)",
      Agent<>(sim::agent_settings(), geometry, Memory<>(layout), sim::haptic_planner()));
  // The paper's descriptor and memory (line histogram, weighted L1, 1 - d) with the paper's thresholds, acting by
  // the fixed skip threshold (FixedThreshold) instead of the reliability the default agent measures.
  AgentSettings paper = sim::agent_settings(0.9f);
  paper.max_novelty = std::numeric_limits<float>::infinity();
  const LineHistogram<> histogram;
  run("paper (line histogram, 1 - d)",
      FixedThresholdAgent<LineHistogram<>, PaperMemory<>>(paper, histogram, PaperMemory<>(histogram.layout()),
                                                          sim::haptic_planner(0.8f)));
  // Another metric: one template argument.
  run("L2 metric",
      Agent<LocalGeometry, Memory<L2>>(sim::agent_settings(), geometry, Memory<L2>(layout), sim::haptic_planner()));
  // The kd-tree index: one template argument.
  using KdMemory = Memory<ScaledL1, KdTreeIndex>;
  run("kd-tree index",
      Agent<LocalGeometry, KdMemory>(sim::agent_settings(), geometry, KdMemory(layout), sim::haptic_planner()));
  // A bounded memory: one setting (the oldest record of the larger label goes).
  run("bounded memory (8 records)",
      Agent<>(sim::agent_settings(), geometry, Memory<>({.layout = layout, .capacity = 8}), sim::haptic_planner()));
  return 0;
}
