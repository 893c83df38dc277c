// Object kinds of the paper's experiments with ground-truth traversability (III, Figs. 6, 8, 11).
#pragma once

#include <array>

namespace feeler::sim {

enum class ObjectKind : unsigned char {
  // data set 1, Fig. 6 (a)-(i)
  Wall,
  Rock,
  BigPlant,
  Shrub,
  SmallShrub,
  TallPlants,
  TallPlant,
  VerticalLogs,
  HorizontalLogs,
  // data set 2, Fig. 8: the two novel objects (the paper does not describe them; ours: a grass
  // tuft and a tree stump with sprouts)
  NovelTraversable,
  NovelNonTraversable,
  // change detection, Fig. 11: A small shrub (a patch to drive through), B flimsy canes (the
  // antenna passes, the robot gets stuck), C twigs with thin leaves
  ShrubPatch,
  FlimsyCanes,
  Twigs,
  // Beyond the paper: what labelled road and off-road LiDAR data sets hold (the descriptor work)
  Fence,       ///< posts and rails or pickets (rigid)
  CarBody,     ///< a parked car (rigid)
  Pole,        ///< a post or lamp pole (rigid)
  Trunk,       ///< a tree trunk with its lowest branches (rigid)
  Hedge,       ///< a trimmed hedge of leaves and thin twigs (bendable)
  GrassPatch,  ///< tall grass over a couple of square metres (bendable)
  // A tree's edge, whose label depends on the place (sim/places.hpp): the same low foliage, either alone (the
  // trunk stands clear of the path: the robot brushes through) or with the trunk just behind it.
  FoliageEdge,       ///< low foliage at a tree's edge, the trunk out of the way (bendable)
  FoliageOverTrunk,  ///< the same foliage with the rigid trunk 0.2-0.35 m behind its front
  // Kinds of the like-real LiDAR sites (examples/evaluate/sim_sites.hpp); not in kExtraKinds, so the
  // descriptor's development data stay as they were. The mesh fence is for LiDAR views: its wires are thinner
  // than the antenna sweep's 1 cm steps and the robot's probe grid, so a probe may slip through the mesh.
  MeshFence,     ///< posts, a top rail and a wire mesh, weeds grown through its foot (rigid)
  ClippedHedge,  ///< a hedge clipped to a dense face: larger leaves packed at its front (bendable)
};

inline constexpr std::array<ObjectKind, 9> kDataSet1 = {
    ObjectKind::Wall,      ObjectKind::Rock,         ObjectKind::BigPlant,
    ObjectKind::Shrub,     ObjectKind::SmallShrub,   ObjectKind::TallPlants,
    ObjectKind::TallPlant, ObjectKind::VerticalLogs, ObjectKind::HorizontalLogs};
inline constexpr std::array<ObjectKind, 2> kDataSet2 = {ObjectKind::NovelTraversable, ObjectKind::NovelNonTraversable};
inline constexpr std::array<ObjectKind, 3> kChangeDetection = {ObjectKind::ShrubPatch, ObjectKind::FlimsyCanes,
                                                               ObjectKind::Twigs};
/// The kinds beyond the paper, for sensors and descriptors; traversable: hedge and grass patch.
inline constexpr std::array<ObjectKind, 6> kExtraKinds = {ObjectKind::Fence, ObjectKind::CarBody,
                                                          ObjectKind::Pole,  ObjectKind::Trunk,
                                                          ObjectKind::Hedge, ObjectKind::GrassPatch};
inline constexpr std::array<ObjectKind, 24> kAllObjectKinds = {ObjectKind::Wall,
                                                               ObjectKind::Rock,
                                                               ObjectKind::BigPlant,
                                                               ObjectKind::Shrub,
                                                               ObjectKind::SmallShrub,
                                                               ObjectKind::TallPlants,
                                                               ObjectKind::TallPlant,
                                                               ObjectKind::VerticalLogs,
                                                               ObjectKind::HorizontalLogs,
                                                               ObjectKind::NovelTraversable,
                                                               ObjectKind::NovelNonTraversable,
                                                               ObjectKind::ShrubPatch,
                                                               ObjectKind::FlimsyCanes,
                                                               ObjectKind::Twigs,
                                                               ObjectKind::Fence,
                                                               ObjectKind::CarBody,
                                                               ObjectKind::Pole,
                                                               ObjectKind::Trunk,
                                                               ObjectKind::Hedge,
                                                               ObjectKind::GrassPatch,
                                                               ObjectKind::FoliageEdge,
                                                               ObjectKind::FoliageOverTrunk,
                                                               ObjectKind::MeshFence,
                                                               ObjectKind::ClippedHedge};

inline const char* to_string(ObjectKind k) {
  switch (k) {
    case ObjectKind::Wall:
      return "wall";
    case ObjectKind::Rock:
      return "rock";
    case ObjectKind::BigPlant:
      return "big plant";
    case ObjectKind::Shrub:
      return "shrub";
    case ObjectKind::SmallShrub:
      return "small shrub";
    case ObjectKind::TallPlants:
      return "tall plants";
    case ObjectKind::TallPlant:
      return "tall plant";
    case ObjectKind::VerticalLogs:
      return "vertical logs";
    case ObjectKind::HorizontalLogs:
      return "horizontal logs";
    case ObjectKind::NovelTraversable:
      return "novel traversable (grass tuft)";
    case ObjectKind::NovelNonTraversable:
      return "novel non-traversable (stump)";
    case ObjectKind::ShrubPatch:
      return "A: small shrub patch";
    case ObjectKind::FlimsyCanes:
      return "B: flimsy canes";
    case ObjectKind::Twigs:
      return "C: twigs with thin leaves";
    case ObjectKind::Fence:
      return "fence";
    case ObjectKind::CarBody:
      return "car body";
    case ObjectKind::Pole:
      return "pole";
    case ObjectKind::Trunk:
      return "tree trunk";
    case ObjectKind::Hedge:
      return "hedge";
    case ObjectKind::GrassPatch:
      return "grass patch";
    case ObjectKind::FoliageEdge:
      return "tree edge foliage";
    case ObjectKind::FoliageOverTrunk:
      return "tree edge over a trunk";
    case ObjectKind::MeshFence:
      return "mesh fence";
    case ObjectKind::ClippedHedge:
      return "clipped hedge";
  }
  return "unknown";
}

/// Ground truth: can the robot drive through it? Flimsy canes are not (the robot gets stuck)
/// although the antenna passes them, as in the paper.
inline constexpr bool is_traversable(ObjectKind k) {
  switch (k) {
    case ObjectKind::Shrub:
    case ObjectKind::SmallShrub:
    case ObjectKind::TallPlants:
    case ObjectKind::TallPlant:
    case ObjectKind::NovelTraversable:
    case ObjectKind::ShrubPatch:
    case ObjectKind::Twigs:
    case ObjectKind::Hedge:
    case ObjectKind::ClippedHedge:
    case ObjectKind::GrassPatch:
    case ObjectKind::FoliageEdge:
      return true;
    default:
      return false;
  }
}

}  // namespace feeler::sim
