// Follows the rules: a folder may include itself.
#pragma once

#include <cstddef>

#include "feeler/core/check.hpp"
