# Dependency lookup: everything comes from Debian packages that ship CMake config files.
include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann 1.4 REQUIRED)  # 1.4 (Debian 12) to 1.12 (tested), through include/feeler/core/nanoflann.hpp
# Another nanoflann.hpp (e.g. ../shared/vendor/nanoflann-1.12.1), searched before the system one: how CI checks
# that feeler builds against the release users on newer distributions, vcpkg or conda get.
set(FEELER_NANOFLANN_INCLUDE_DIR "" CACHE PATH "Folder with a nanoflann.hpp to use instead of the system one")
if(FEELER_NANOFLANN_INCLUDE_DIR AND NOT EXISTS ${FEELER_NANOFLANN_INCLUDE_DIR}/nanoflann.hpp)
  message(FATAL_ERROR "FEELER_NANOFLANN_INCLUDE_DIR: no nanoflann.hpp in ${FEELER_NANOFLANN_INCLUDE_DIR}")
endif()

if(FEELER_BUILD_TESTS)
  find_package(doctest REQUIRED)
endif()
if(FEELER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# PCL is optional and only ever reaches examples/ and the comparison benchmark.
set(FEELER_HAVE_PCL OFF)
if(NOT FEELER_WITH_PCL STREQUAL "OFF")
  # PCL's io component brings VTK, whose VTK::mpi target needs MPI::MPI_C: found only with C enabled.
  enable_language(C)
  if(FEELER_WITH_PCL STREQUAL "ON")
    find_package(PCL REQUIRED COMPONENTS common io filters kdtree sample_consensus segmentation registration octree)
  else()
    find_package(PCL QUIET COMPONENTS common io filters kdtree sample_consensus segmentation registration octree)
  endif()
  if(PCL_FOUND)
    set(FEELER_HAVE_PCL ON)
  endif()
endif()
message(STATUS "feeler: PCL adapter and parity tests: ${FEELER_HAVE_PCL}")
