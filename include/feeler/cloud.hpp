// Everything in feeler/cloud/: the point-cloud concept, its built-in models and operations.
#pragma once

#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/kdtree.hpp"
#include "feeler/cloud/neighbor_count.hpp"
#include "feeler/cloud/radius_grid.hpp"
#include "feeler/cloud/radius_thinning.hpp"
#include "feeler/cloud/strided_view.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/cloud/transform.hpp"
#include "feeler/cloud/voxel_grid.hpp"
#include "feeler/cloud/voxel_key.hpp"
