// Everything in feeler/cloud/: the point-cloud concept, its built-in models and operations.
#pragma once

#include "feeler/cloud/background_model.hpp"
#include "feeler/cloud/cell_grid.hpp"
#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/for_each_point.hpp"
#include "feeler/cloud/frame_voxels.hpp"
#include "feeler/cloud/kdtree.hpp"
#include "feeler/cloud/neighbor_count.hpp"
#include "feeler/cloud/radius_grid.hpp"
#include "feeler/cloud/radius_thinning.hpp"
#include "feeler/cloud/strided_view.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/cloud/transform.hpp"
#include "feeler/cloud/voxel_count.hpp"
#include "feeler/cloud/voxel_grid.hpp"
#include "feeler/cloud/voxel_key.hpp"
#include "feeler/cloud/voxel_table.hpp"
