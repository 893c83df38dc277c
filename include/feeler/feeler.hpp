// Umbrella header: all of feeler. Each component header is usable on its own.
#pragma once

#include "feeler/version.hpp"
#include "feeler/cloud.hpp"
#include "feeler/descriptor.hpp"
#include "feeler/memory.hpp"
#include "feeler/planner.hpp"
#include "feeler/antenna.hpp"
#include "feeler/gist.hpp"
#include "feeler/calibration.hpp"
#include "feeler/sim.hpp"
#include "feeler/agent.hpp"
