// Moved: this header is now feeler/geometry/plane_model.hpp (RANSAC and its models serve the calibration and the
// agent's ground estimate alike). This forwarding header keeps the old path compiling for one release.
#pragma once

#include "feeler/geometry/plane_model.hpp"
