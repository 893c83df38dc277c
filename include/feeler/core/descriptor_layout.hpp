// Moved: this header is now feeler/descriptor/descriptor_layout.hpp (the generic layout lives with the
// descriptors; the memory names it from there). This forwarding header keeps the old path compiling for one
// release.
#pragma once

#include "feeler/descriptor/descriptor_layout.hpp"
