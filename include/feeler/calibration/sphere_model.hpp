// Moved: this header is now feeler/geometry/sphere_model.hpp (RANSAC and its models serve the calibration and the
// agent's ground estimate alike). This forwarding header keeps the old path compiling for one release.
#pragma once

#include "feeler/geometry/sphere_model.hpp"
