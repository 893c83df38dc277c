// Planted: geometry may include cloud, but not cloud's detail/ (as the sphere model once did).
#pragma once

#include "feeler/cloud/detail/scan.hpp"
#include "feeler/cloud/scan.hpp"
