// From a PCD file to a traversability decision, with PCL doing only the file I/O: load, crop to
// the antenna's reach above the ground, 1 cm voxels, line histogram, recall (paper II.C-D).
//   feeler_pcl_decide                                   simulate: write a memory file and a frame, then decide
//   feeler_pcl_decide frame.pcd memory.journal [ground_y_m]  decide on a frame against a stored memory
// The memory file is feeler's memory journal (feeler/memory/journal.hpp), as a robot keeps it.
#include <pcl/io/pcd_io.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <feeler/cloud.hpp>
#include <feeler/descriptor.hpp>
#include <feeler/memory.hpp>
#include <feeler/sim.hpp>

#include "feeler_pcl.hpp"

namespace {

/// Where the antenna can reach (paper II.C: drop what is out of reach) and what is not ground: the
/// library's defaults are a 1 m reach centred on the camera (the joint sits next to it), the level
/// ground y = 0.3 m below it (paper III) and 2 cm of clearance for sensor noise.
using ReachAboveGround = feeler::ReachAboveGround<float>;

using Histogram = feeler::LineHistogram<>;  // paper: 16 x 14 bins, 56 values

struct Described {
  feeler::VoxelResult<float> voxels;
  Histogram::Result histogram;
};

template <feeler::PointCloud C>
Described describe(const C& frame, const ReachAboveGround& region) {
  feeler::VoxelGrid<float> grid({.leaf_size_m = 0.01f});  // paper II.C: 1 cm
  Described d{grid.downsample(frame, region), {}};
  d.histogram = Histogram().compute(d.voxels.centroids);
  return d;
}

using Memory = feeler::PersistentMemory<>;  // the memory file is feeler's own journal

/// Opens an existing memory journal read-only: deciding writes nothing, and works beside the robot writing it.
Memory open_memory(const std::string& path) {
  return Memory::open_read_only(path, {.memory = {.layout = Histogram().layout()}});
}

/// No arguments: what a robot would have learnt by probing data set 1 (paper Fig. 6), with the
/// simulator's ground truth standing in for the probes, and a new encounter to decide on.
void simulate(const std::string& frame_path, const std::string& memory_path) {
  const feeler::sim::DepthCamera camera;
  std::filesystem::remove(memory_path);  // start the demo memory afresh
  Memory memory = Memory::open(memory_path, {.memory = {.layout = Histogram().layout()}});
  double time_s = 0;
  for (const feeler::sim::ObjectKind kind : feeler::sim::kDataSet1) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const auto scene = feeler::sim::make_scene(kind, seed);
      const Described d = describe(camera.render(scene.world, scene.T_world_camera, seed), ReachAboveGround{});
      memory.add(d.histogram.values(),
                 is_traversable(kind) ? feeler::Label::Traversable : feeler::Label::NotTraversable, time_s += 60);
    }
  }
  std::printf("simulated: %zu probed encounters (data set 1, 3 approaches each) -> %s\n", memory.size(),
              memory_path.c_str());

  const auto kind = feeler::sim::ObjectKind::Rock;
  const auto scene = feeler::sim::make_scene(kind, 42);  // a rock not seen before
  auto frame = feeler::pcl_adapter::to_pcl(camera.render(scene.world, scene.T_world_camera, 42));
  frame.width = static_cast<std::uint32_t>(camera.settings().width_px);  // organised, row-major, as a Kinect gives it
  frame.height = static_cast<std::uint32_t>(camera.settings().height_px);
  if (pcl::io::savePCDFileBinaryCompressed(frame_path, frame) != 0) {
    throw std::runtime_error("cannot write " + frame_path);
  }
  std::printf("simulated: a new encounter with a %s (ground truth: %s) -> %s\n", to_string(kind),
              is_traversable(kind) ? "traversable" : "not traversable", frame_path.c_str());
}

}  // namespace

int main(int argc, char** argv) try {
  std::string frame_path = "feeler_pcl_demo_frame.pcd", memory_path = "feeler_pcl_demo_memory.journal";
  ReachAboveGround region;
  if (argc == 1) {
    simulate(frame_path, memory_path);
  } else if (argc == 3 || argc == 4) {
    frame_path = argv[1];
    memory_path = argv[2];
    if (argc == 4) region.ground = feeler::GroundPlane<float>::level(std::stof(argv[3]));
  } else {
    std::printf("usage: %s [frame.pcd memory.journal [ground_y_m]]\n", argv[0]);
    return 2;
  }

  pcl::PointCloud<pcl::PointXYZ> frame;
  if (pcl::io::loadPCDFile(frame_path, frame) != 0) {
    std::printf("cannot read %s\n", frame_path.c_str());
    return 1;
  }
  const Memory memory = open_memory(memory_path);
  std::printf("frame: %u x %u = %zu points from %s; memory: %zu records (%zu traversable) from %s\n", frame.width,
              frame.height, frame.size(), frame_path.c_str(), memory.size(),
              memory.memory().count(feeler::Label::Traversable), memory_path.c_str());

  // feeler reads the PCL cloud in place (feeler_pcl.hpp): crop and voxelise in one pass, then describe.
  const Described object = describe(frame, region);
  std::printf("invalid (NaN): %zu, out of reach or ground: %zu, object: %zu points -> %zu voxels of 1 cm\n",
              object.voxels.counts.non_finite, object.voxels.counts.outside, object.voxels.counts.kept,
              object.voxels.centroids.size());
  if (object.voxels.centroids.empty()) {
    std::printf("decision: nothing to decide (no object within reach)\n");
    return 0;
  }
  const feeler::Recall recall = memory.recall(object.histogram.values());
  std::printf("nearest records:");
  for (const feeler::Neighbor& n : recall.neighbors)
    std::printf(" #%llu %s (d %.3f)", static_cast<unsigned long long>(n.id), to_string(n.label), n.distance);
  std::printf("\ndecision: %s (confidence %.2f, novelty %.3f)\n", to_string(recall.label), recall.confidence,
              recall.novelty);
} catch (const std::exception& e) {
  std::printf("error: %s\n", e.what());
  return 1;
}
