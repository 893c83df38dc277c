// Everything in feeler/geometry/: seeded RANSAC over any model, the sphere model (the antenna's tip,
// paper II.B), the tilt-limited plane model (the ground), the rigid fit from paired points and the rotation
// between two directions.
#pragma once

#include "feeler/geometry/plane_model.hpp"
#include "feeler/geometry/ransac.hpp"
#include "feeler/geometry/rigid_fit.hpp"
#include "feeler/geometry/rotation.hpp"
#include "feeler/geometry/sphere_model.hpp"
