// Everything in feeler/agent/: the assessing agent of paper Fig. 3 and what its decisions report.
#pragma once

#include "feeler/agent/agent.hpp"
#include "feeler/agent/decision.hpp"
#include "feeler/agent/object_region.hpp"
