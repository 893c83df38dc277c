// Moved: this header is now feeler/descriptor/line_histogram_layout.hpp (it holds the line histogram's layout
// alone; the generic layout is feeler/descriptor/descriptor_layout.hpp). This forwarding header keeps the old
// path compiling for one release.
#pragma once

#include "feeler/descriptor/line_histogram_layout.hpp"
