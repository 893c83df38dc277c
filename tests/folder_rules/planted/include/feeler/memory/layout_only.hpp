// Planted: memory may include the descriptor's layout header alone, not a descriptor, nor the agent.
#pragma once

#include "feeler/agent.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"
#include "feeler/descriptor/local_geometry.hpp"
