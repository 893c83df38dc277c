// Everything in feeler/calibration/: background model, RANSAC, sphere and rigid fits, and the
// babbling calibrator that finds T_antenna_camera (paper II.B, thesis 4.3).
#pragma once

#include "feeler/calibration/babbling.hpp"
#include "feeler/calibration/calibrator.hpp"
#include "feeler/calibration/depth_source.hpp"
#include "feeler/calibration/plane_model.hpp"
#include "feeler/calibration/ransac.hpp"
#include "feeler/calibration/rigid_fit.hpp"
#include "feeler/calibration/sphere_model.hpp"
#include "feeler/cloud/background_model.hpp"  // a point-cloud operation, in cloud/
