// Fuzz target: the robot's whole cloud path on arbitrary float triples (NaN, infinities, 1e38, denormals):
// finite, the reach crop, 1 cm voxels, both descriptors, a memory add and recall, and the haptic plan. Every
// stage must give a defined result: finite descriptor values, a plan whose scores are finite.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <feeler/feeler.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace feeler;
  Cloud<float> frame;
  for (std::size_t at = 0; at + 12 <= size && frame.size() < 4096; at += 12) {
    float v[3];
    std::memcpy(v, data + at, sizeof v);
    frame.emplace_back(v[0], v[1], v[2]);
  }
  static VoxelGrid<float> voxels({.leaf_size_m = 0.01f});  // reuses its buffers: not const
  static const ReachAboveGround<float> reach{
      {Point3<float>(0.05f, 0.1f, 0), 1.0f}, GroundPlane<float>::level(0.3f), 0.02f};
  static const LineHistogram<16, 14> paper;
  static const LocalGeometry geometry;
  static const HapticPlanner<float> planner;

  const Cloud<float> all = finite(frame).points;
  for (const auto& p : all)
    if (!p.allFinite()) std::abort();
  const Cloud<float> object = voxels.downsample(frame, reach).centroids;
  for (const auto& p : object)
    if (!p.allFinite()) std::abort();
  for (const std::vector<float>& d : {describe(paper, all), describe(geometry, object)})
    for (float v : d)
      if (!std::isfinite(v)) std::abort();

  Memory<> memory(geometry.layout());
  const std::vector<float> d = describe(geometry, object);
  memory.add(d, Label::Traversable, 0.0);
  memory.add(describe(geometry, all), Label::NotTraversable, 1.0);
  const Recall r = memory.recall(d);
  if (!std::isfinite(r.confidence) || r.neighbors.empty()) std::abort();

  const Plan<float> plan = planner.plan(all, 0.5f);
  for (const auto& t : plan.targets)
    if (!std::isfinite(t.score)) std::abort();
  for (const auto& c : plan.cut)
    if (!std::isfinite(c.score)) std::abort();
  return 0;
}
