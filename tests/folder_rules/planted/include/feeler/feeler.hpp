// Planted: the top level may include any folder but sim and testing.
#pragma once

#include "feeler/agent.hpp"
#include "feeler/testing/suite.hpp"
