# Dependency lookup: everything comes from Debian packages that ship CMake config files.
include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)  # std::thread in core/execution.hpp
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

# Configure prints one line per optional part, "feeler: <part>: <state>", and looks for a part's packages only
# when something enabled uses them. A package's own lookup chatter (PCL's OpenNI, VTK and MPI probes, pkg-config,
# compiler checks) is kept below STATUS between feeler_quiet_begin and feeler_quiet_end; `cmake --log-level=VERBOSE`
# (which wins over the variable) shows it again.
function(feeler_optional_part part state)
  message(STATUS "feeler: ${part}: ${state}")
endfunction()
macro(feeler_quiet_begin)
  set(_feeler_saved_log_level "${CMAKE_MESSAGE_LOG_LEVEL}")
  set(CMAKE_MESSAGE_LOG_LEVEL NOTICE)
endmacro()
macro(feeler_quiet_end)
  set(CMAKE_MESSAGE_LOG_LEVEL "${_feeler_saved_log_level}")
endmacro()

# PCL is optional and only ever reaches examples/ and the comparison benchmark.
set(FEELER_HAVE_PCL OFF)
if(FEELER_WITH_PCL STREQUAL "OFF")
  feeler_optional_part("PCL adapter" "OFF (FEELER_WITH_PCL=OFF)")
elseif(NOT FEELER_BUILD_EXAMPLES AND NOT FEELER_BUILD_BENCH)
  feeler_optional_part("PCL adapter" "OFF (not searched: no examples or benchmarks to use it)")
else()
  set(_feeler_pcl_components common io filters kdtree sample_consensus segmentation registration octree)
  feeler_quiet_begin()
  # PCL's io component brings VTK, whose VTK::mpi target needs MPI::MPI_C: found only with C enabled.
  enable_language(C)
  if(FEELER_WITH_PCL STREQUAL "ON")
    find_package(PCL REQUIRED COMPONENTS ${_feeler_pcl_components})
  else()
    find_package(PCL QUIET COMPONENTS ${_feeler_pcl_components})
  endif()
  feeler_quiet_end()
  if(PCL_FOUND)
    set(FEELER_HAVE_PCL ON)
    feeler_optional_part("PCL adapter" "ON (PCL ${PCL_VERSION}: examples/pcl, parity tests, bench_side_by_side_pcl)")
  else()
    feeler_optional_part("PCL adapter" "OFF (PCL not found; Debian: libpcl-dev)")
  endif()
endif()
