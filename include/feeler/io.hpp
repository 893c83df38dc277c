// Everything in feeler/io/: header-only readers of point files (.pcd as PCL writes them, .xyz text).
#pragma once

#include "feeler/io/pcd.hpp"
#include "feeler/io/points.hpp"
#include "feeler/io/read_error.hpp"
#include "feeler/io/xyz.hpp"
// The frames they take: any PointCloud (cloud/traits.hpp), and raw sensor buffers through StridedView.
#include "feeler/cloud/strided_view.hpp"
#include "feeler/cloud/traits.hpp"
