# ccache where the machine has one: a rebuild after a branch switch or a fresh build folder then compiles only
# what changed (scripts/test starts from an empty folder each time). Never required, and not used when the
# user chose a launcher or set FEELER_CCACHE=OFF; the build times in docs/performance.md are without it.
set(FEELER_CCACHE AUTO CACHE STRING "Compile through ccache when it is installed (ON, OFF, AUTO)")
set_property(CACHE FEELER_CCACHE PROPERTY STRINGS ON OFF AUTO)
if(NOT FEELER_CCACHE STREQUAL "OFF" AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(FEELER_CCACHE_PROGRAM ccache)
  if(FEELER_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${FEELER_CCACHE_PROGRAM}")
    message(STATUS "feeler: compiling through ${FEELER_CCACHE_PROGRAM}")
  elseif(FEELER_CCACHE STREQUAL "ON")
    message(FATAL_ERROR "FEELER_CCACHE=ON, but no ccache was found")
  endif()
endif()
