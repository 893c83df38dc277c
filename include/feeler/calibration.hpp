// Everything in feeler/calibration/: the babbling calibrator that finds T_antenna_camera (paper II.B,
// thesis 4.3), its babbling poses and depth-source concept. It also brings what it is built from, as it
// did before RANSAC and its models moved to feeler/geometry/: the geometry and the background model.
#pragma once

#include "feeler/calibration/babbling.hpp"
#include "feeler/calibration/calibrator.hpp"
#include "feeler/calibration/depth_source.hpp"
#include "feeler/cloud/background_model.hpp"  // a point-cloud operation, in cloud/
#include "feeler/geometry.hpp"
