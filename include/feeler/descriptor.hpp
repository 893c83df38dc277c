// Everything in feeler/descriptor/: the line-histogram object descriptor of paper II.C (N, W, P, rho per line).
#pragma once

#include "feeler/descriptor/bin_grid.hpp"
#include "feeler/descriptor/counts.hpp"
#include "feeler/descriptor/descriptor.hpp"
#include "feeler/descriptor/dynamic_line_histogram.hpp"
#include "feeler/descriptor/layout.hpp"
#include "feeler/descriptor/line_histogram.hpp"
#include "feeler/descriptor/line_metrics.hpp"
#include "feeler/descriptor/window.hpp"
