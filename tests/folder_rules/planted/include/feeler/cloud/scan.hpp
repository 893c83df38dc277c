// A folder may include its own detail/.
#pragma once

#include "feeler/cloud/detail/scan.hpp"
