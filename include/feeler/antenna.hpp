// Everything in feeler/antenna/: kinematics, the driver concept and the plan executor (paper II.B, II.F).
#pragma once

#include "feeler/antenna/clock.hpp"
#include "feeler/antenna/driver.hpp"
#include "feeler/antenna/executor.hpp"
#include "feeler/antenna/kinematics.hpp"
#include "feeler/antenna/probe_result.hpp"
