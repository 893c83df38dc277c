// Quickstart: depth frames in, "can I drive through this?" out. Twelve simulated encounters are
// probed (their labels stored), then a new object is judged from depth alone.
#include <cstdio>

#include <feeler/feeler.hpp>
#include <feeler/sim.hpp>  // stands in for the robot's depth sensor and its antenna

int main() {
  using namespace feeler;
  sim::DepthCamera camera;
  VoxelGrid<float> voxels({.leaf_size_m = 0.01f});  // paper II.C: 1 cm
  // What the antenna can touch: 1 m around its joint, above the ground (the camera is 0.3 m up, y down).
  const ReachAboveGround<float> reach{{Point3<float>(0.05f, 0.1f, 0), 1.0f}, GroundPlane<float>::level(0.3f), 0.02f};
  const LocalGeometry geometry;        // the recommended descriptor (the paper's is LineHistogram<16, 14>)
  Memory<> memory(geometry.layout());  // k = 5 nearest, confidence relative to the memory's own spread

  auto describe = [&](sim::ObjectKind kind, std::uint64_t seed) {
    const sim::Scene scene = sim::make_scene(kind, seed);
    const Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, seed);
    Cloud<float> object = voxels.downsample(frame, reach).centroids;
    for (auto& p : object) p.y() -= 0.3f;  // descriptors take the ground frame: the ground is y = 0
    return feeler::describe(geometry, object);
  };
  double time_s = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {  // what the antenna found on three approaches each
    memory.add(describe(sim::ObjectKind::Shrub, seed), Label::Traversable, time_s += 60);
    memory.add(describe(sim::ObjectKind::TallPlants, seed), Label::Traversable, time_s += 60);
    memory.add(describe(sim::ObjectKind::Rock, seed), Label::NotTraversable, time_s += 60);
    memory.add(describe(sim::ObjectKind::Wall, seed), Label::NotTraversable, time_s += 60);
  }

  const Recall r = memory.recall(describe(sim::ObjectKind::Shrub, 10));
  std::printf("new shrub: %s (confidence %.2f from %zu neighbours, novelty %.1f spreads)\n", to_string(r.label),
              r.confidence, r.neighbors.size(), r.novelty);
}
