// Umbrella header: the whole method (paper II.A-G). Each component header is usable on its own.
// The simulator is a test bed, not part of a robot's build: include "feeler/sim.hpp" for it.
#pragma once

#include "feeler/agent.hpp"
#include "feeler/antenna.hpp"
#include "feeler/calibration.hpp"
#include "feeler/cloud.hpp"
#include "feeler/descriptor.hpp"
#include "feeler/geometry.hpp"
#include "feeler/gist.hpp"
#include "feeler/io.hpp"
#include "feeler/memory.hpp"
#include "feeler/persistence.hpp"
#include "feeler/planner.hpp"
#include "feeler/version.hpp"
