// Planted: the library never prints; nanoflann comes through core/nanoflann.hpp; no relative includes.
#pragma once

#include <iostream>
#include <nanoflann.hpp>
#include "../../examples/common/labelled_views.hpp"
