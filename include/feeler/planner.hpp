// Everything in feeler/planner/: the haptic interaction planner of paper II.E-F.
#pragma once

#include "feeler/planner/haptic_planner.hpp"
#include "feeler/planner/ordering.hpp"
#include "feeler/planner/plan.hpp"
#include "feeler/planner/scoring.hpp"
#include "feeler/planner/settings.hpp"
