// Everything in feeler/sim/: simulated world, depth camera, LiDAR, antenna, robot (paper III), and the
// agent's settings for the simulated robot.
#pragma once

#include "feeler/sim/agent_setup.hpp"
#include "feeler/sim/antenna.hpp"
#include "feeler/sim/calibration_rig.hpp"
#include "feeler/sim/depth_camera.hpp"
#include "feeler/sim/lidar.hpp"
#include "feeler/sim/mission_rig.hpp"
#include "feeler/sim/object_kind.hpp"
#include "feeler/sim/objects.hpp"
#include "feeler/sim/places.hpp"
#include "feeler/sim/ray.hpp"
#include "feeler/sim/robot.hpp"
#include "feeler/sim/scene.hpp"
#include "feeler/sim/shapes.hpp"
#include "feeler/sim/views.hpp"
#include "feeler/sim/world.hpp"
