// Follows the rules: testing lifts the ban on doctest for itself.
#pragma once

#include <doctest/doctest.h>

#include "feeler/memory/index.hpp"
