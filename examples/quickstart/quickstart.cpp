// Quickstart: depth frames in, "can I drive through this?" out. Two simulated encounters are
// probed (their labels stored), then a third object is judged from depth alone.
#include <cstdio>

#include <feeler/feeler.hpp>
#include <feeler/sim.hpp>  // stands in for the robot's depth sensor

int main() {
  using namespace feeler;
  sim::DepthCamera camera;
  VoxelGrid<float> voxels({.leaf_size_m = 0.01f});                  // paper II.C: 1 cm
  const Sphere<float> reach{.center = {0, 0.1f, 0}, .radius_m = 1};  // what the antenna can touch
  LineHistogram<16, 14> histogram;                                   // paper II.C: 16 x 14 bins
  Memory<> memory(histogram.layout());                               // k = 5 nearest, brute force

  auto describe = [&](sim::ObjectKind kind, std::uint64_t seed) {
    const sim::Scene scene = sim::make_scene(kind, seed);
    const Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, seed);
    return histogram.compute(voxels.downsample(frame, reach).centroids);
  };
  memory.add(describe(sim::ObjectKind::Shrub, 1).values(), Label::Traversable, 0.0);  // antenna got through
  memory.add(describe(sim::ObjectKind::Rock, 2).values(), Label::NotTraversable, 1.0);  // antenna was blocked

  const Recall r = memory.recall(describe(sim::ObjectKind::Shrub, 3).values());
  std::printf("new shrub: %s (confidence %.2f from %zu neighbours)\n", to_string(r.label), r.confidence,
              r.neighbors.size());
}
