cmake_minimum_required(VERSION 3.20)

# The version lives in include/feeler/version.hpp; read it so the two never disagree.
file(STRINGS include/feeler/version.hpp _feeler_version_lines REGEX "#define FEELER_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_line IN LISTS _feeler_version_lines)
  string(REGEX MATCH "FEELER_VERSION_([A-Z]+) ([0-9]+)" _ "${_line}")
  set(_feeler_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
endforeach()
project(feeler VERSION ${_feeler_MAJOR}.${_feeler_MINOR}.${_feeler_PATCH}
        DESCRIPTION "Self-supervised traversability from haptic cues, header-only C++20"
        LANGUAGES CXX)

string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" FEELER_TOP_LEVEL)
option(FEELER_BUILD_TESTS "Build the doctest suite" ${FEELER_TOP_LEVEL})
option(FEELER_BUILD_EXAMPLES "Build the examples" ${FEELER_TOP_LEVEL})
option(FEELER_BUILD_BENCH "Build the Google Benchmark programs" ${FEELER_TOP_LEVEL})
option(FEELER_INSTALL "Generate the install target" ${FEELER_TOP_LEVEL})
option(FEELER_HEADER_TESTS "Compile every public header on its own (with FEELER_BUILD_TESTS)" ON)
option(FEELER_SANITIZE "Build the project's own targets with address+undefined sanitizers" OFF)
set(FEELER_WITH_PCL AUTO CACHE STRING "Build the PCL adapter, parity tests and comparison benchmark (ON, OFF, AUTO)")
set_property(CACHE FEELER_WITH_PCL PROPERTY STRINGS ON OFF AUTO)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(FeelerDependencies)
include(FeelerWarnings)

add_library(feeler INTERFACE)
add_library(feeler::feeler ALIAS feeler)
target_compile_features(feeler INTERFACE cxx_std_20)
target_include_directories(feeler INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(feeler INTERFACE Eigen3::Eigen nanoflann::nanoflann)
if(FEELER_NANOFLANN_INCLUDE_DIR)
  message(STATUS "feeler: nanoflann.hpp from ${FEELER_NANOFLANN_INCLUDE_DIR}")
  target_include_directories(feeler BEFORE INTERFACE $<BUILD_INTERFACE:${FEELER_NANOFLANN_INCLUDE_DIR}>)
endif()

if(FEELER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FEELER_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(FEELER_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FEELER_INSTALL)
  include(FeelerInstall)
endif()
