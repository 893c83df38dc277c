// Labelled object views for the descriptor experiments: the simulated Kinect as the paper's robot has it,
// the same kinds through spinning LiDARs at road ranges, and degraded Kinect views. Each view is an
// object's points in the levelled ground frame, with its label and its object instance (the group that
// grouped leave-one-out leaves out together).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "feeler/agent/object_region.hpp"
#include "feeler/cloud/voxel_grid.hpp"
#include "feeler/core/label.hpp"
#include "feeler/sim.hpp"

namespace feeler_examples {

using namespace feeler;

struct View {
  sim::ObjectKind kind{};
  std::uint64_t instance = 0;  ///< object seed: the group
  std::uint64_t view = 0;
  Label label = Label::NotTraversable;
  Cloud<float> points;  ///< levelled ground frame (y down, ground y = 0)
};

/// How the Kinect view is spoiled (the degraded views).
enum class KinectVariant { Clean, Subsample2, Subsample4, Subsample8, NoiseX2, HalfOccluded };

inline const char* to_string(KinectVariant v) {
  switch (v) {
    case KinectVariant::Clean:
      return "kinect";
    case KinectVariant::Subsample2:
      return "every 2nd pixel";
    case KinectVariant::Subsample4:
      return "every 4th pixel";
    case KinectVariant::Subsample8:
      return "every 8th pixel";
    case KinectVariant::NoiseX2:
      return "twice the noise";
    case KinectVariant::HalfOccluded:
      return "half occluded";
  }
  return "?";
}

inline Label truth(sim::ObjectKind k) { return sim::is_traversable(k) ? Label::Traversable : Label::NotTraversable; }

/// The object as the agent perceives it: 1 cm voxels within the antenna's 1 m reach and 2 cm above the ground
/// (AgentSettings' defaults, the simulated antenna's joint), moved to the ground frame (camera 0.3 m up).
inline Cloud<float> perceive(const Cloud<float>& frame_C) {
  const Point3<float> joint_C = sim::SimAntenna::Settings{}.joint_in_camera_m.cast<float>();
  const ReachAboveGround<float> region{{joint_C, 1.0f}, GroundPlane<float>::level(0.3f), 0.02f};
  VoxelGrid<float> voxels({.leaf_size_m = 0.01f});
  Cloud<float> out = voxels.downsample(frame_C, region).centroids;
  for (auto& p : out) p.y() -= 0.3f;
  return out;
}

inline View kinect_sample(sim::ObjectKind kind, std::uint64_t instance, std::uint64_t view, KinectVariant variant) {
  const sim::Scene scene = sim::make_scene_view(kind, instance, view);
  sim::DepthCamera::Settings cs;
  if (variant == KinectVariant::NoiseX2) cs = sim::with_noise(cs, 2.0);
  const sim::DepthCamera camera(cs);
  Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, instance * 7919 + view * 104729 + 1);
  const int step = variant == KinectVariant::Subsample2   ? 2
                   : variant == KinectVariant::Subsample4 ? 4
                   : variant == KinectVariant::Subsample8 ? 8
                                                          : 1;
  if (step > 1) frame = sim::subsample(frame, cs.width_px, step);
  if (variant == KinectVariant::HalfOccluded)
    sim::occlude_half(frame, camera, scene.object, scene.T_world_camera, (instance + view) % 2 == 0);
  return {kind, instance, view, truth(kind), perceive(frame)};
}

inline View lidar_sample(sim::ObjectKind kind, std::uint64_t instance, std::uint64_t view,
                         const sim::LidarSettings& lidar) {
  const sim::LidarView v = sim::lidar_view(kind, instance, view, lidar);
  return {kind, instance, view, truth(kind), v.segment};
}

/// The kinds of the descriptor experiments: data set 1 (paper Fig. 6) and the extra kinds.
inline std::vector<sim::ObjectKind> study_kinds() {
  std::vector<sim::ObjectKind> k;
  for (auto kind : sim::kDataSet1) k.push_back(kind);
  for (auto kind : sim::kExtraKinds) k.push_back(kind);
  return k;
}

}  // namespace feeler_examples
