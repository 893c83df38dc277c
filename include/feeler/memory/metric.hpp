// Moved: this header is now feeler/memory/metric_concepts.hpp (the concepts; the built-in metrics are
// feeler/memory/metrics.hpp). This forwarding header keeps the old path compiling for one release.
#pragma once

#include "feeler/memory/metric_concepts.hpp"
