// The part of a frame the agent assesses (paper II.C): within the antenna's reach and above the ground.
#pragma once

#include "feeler/cloud/region.hpp"

// The region type itself, ReachAboveGround (the reach intersected with the half-space above a
// GroundPlane, plus clearance), lives with the other regions in cloud/region.hpp, where the block
// scans give it their fast path (cloud/detail/region_scan.hpp).
