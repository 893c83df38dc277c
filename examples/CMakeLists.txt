# Each example folder with a CMakeLists.txt is added (consumer/ is a separate project that
# finds an installed feeler; the install test builds it).
file(GLOB _feeler_example_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _feeler_example_dirs)
foreach(_dir IN LISTS _feeler_example_dirs)
  if(NOT _dir STREQUAL "consumer" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()


# The examples that CI runs for what they print, not for their speed, compile at -O1 in Release: their time
# is the optimiser's as much as the parser's (g++ 12: policies 29 -> 20 CPU-s, robot_integration 24 -> 15,
# custom_descriptor 22 -> 18, the calibration lesson 25 -> 21; the PCL and fleet examples handle one frame or a
# few messages). The demo and the evaluation and memory tools keep the build type's level: their speed is part of
# what they show. So do the Python module and the benchmarks, but for a checking build (FEELER_CHECK_BUILD).
set(_feeler_examples_at_o1 feeler_quickstart feeler_policies feeler_robot_integration feeler_custom_descriptor
    feeler_custom_index feeler_custom_reliability feeler_extending_conformance feeler_serial_antenna_demo
    test_serial_antenna feeler_pcl_decide feeler_fleet_robot test_fleet)
foreach(_lesson IN ITEMS 01_point_clouds 02_descriptor 03_memory 04_haptic_plan 05_gist_gate 06_calibration)
  list(APPEND _feeler_examples_at_o1 feeler_lesson_${_lesson})
endforeach()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  foreach(_target IN LISTS _feeler_examples_at_o1)
    if(TARGET ${_target})
      target_compile_options(${_target} PRIVATE -O1)
    endif()
  endforeach()
endif()
