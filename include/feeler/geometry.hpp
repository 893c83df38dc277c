// Everything in feeler/geometry/: seeded RANSAC over any model, the sphere model (the antenna's tip,
// paper II.B), the tilt-limited plane model (the ground) and the rigid fit from paired points.
#pragma once

#include "feeler/geometry/plane_model.hpp"
#include "feeler/geometry/ransac.hpp"
#include "feeler/geometry/rigid_fit.hpp"
#include "feeler/geometry/sphere_model.hpp"
