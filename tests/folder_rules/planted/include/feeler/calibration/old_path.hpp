// Planted: calibration may not include sim (no row lists it), even through an umbrella header.
#pragma once

#include "feeler/sim.hpp"
