// Everything in feeler/agent/: the assessing agent of paper Fig. 3, what its decisions report, and the
// mission runner that drives a robot through that loop.
#pragma once

#include "feeler/agent/agent.hpp"
#include "feeler/agent/decision.hpp"
#include "feeler/agent/ground_estimator.hpp"
#include "feeler/agent/mission.hpp"
#include "feeler/agent/object_region.hpp"
#include "feeler/agent/robot_base.hpp"
#include "feeler/agent/scene_check.hpp"
#include "feeler/agent/stuck_detector.hpp"
// The frames they take: any PointCloud (cloud/traits.hpp), and raw sensor buffers through StridedView.
#include "feeler/cloud/strided_view.hpp"
#include "feeler/cloud/traits.hpp"
