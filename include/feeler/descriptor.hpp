// Everything in feeler/descriptor/: the Descriptor concept, the paper's line histogram (II.C), the local
// geometry for real views, concatenation, and the recommended default.
#pragma once

#include "feeler/descriptor/bin_grid.hpp"
#include "feeler/descriptor/concatenation.hpp"
#include "feeler/descriptor/counts.hpp"
#include "feeler/descriptor/descriptor.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"
#include "feeler/descriptor/dynamic_line_histogram.hpp"
#include "feeler/descriptor/front_view.hpp"
#include "feeler/descriptor/line_histogram.hpp"
#include "feeler/descriptor/line_histogram_layout.hpp"
#include "feeler/descriptor/line_metrics.hpp"
#include "feeler/descriptor/local_geometry.hpp"
#include "feeler/descriptor/local_shape.hpp"
#include "feeler/descriptor/recommended.hpp"
#include "feeler/descriptor/window.hpp"
