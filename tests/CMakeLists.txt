# One doctest executable per component folder (tests/<component>/*.cpp), so a change to one
# component rebuilds one binary; plus per-header self-containment and concept-rejection tests.
include(${PROJECT_SOURCE_DIR}/cmake/FeelerTesting.cmake)

add_library(feeler_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(feeler_doctest_main PUBLIC doctest::doctest)
feeler_project_target(feeler_doctest_main)

file(GLOB _feeler_test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir IN LISTS _feeler_test_dirs)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_dir} AND NOT _dir MATCHES "^(compile_fail|fuzz)$")
    file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/*.cpp)
    if(_sources)
      feeler_add_doctest(test_${_dir} ${_sources})
    endif()
  endif()
endforeach()

# test_cloud runs most of its cases over every point-cloud model, float and double: its compile time is the
# optimiser's on those instantiations (-O3: 133 CPU-s, -O1: 81, g++ 12). The code under test is the same
# header code, at -O3 in every other binary and in the demo.
if(TARGET test_cloud AND CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(test_cloud PRIVATE -O1)
endif()

# With FEELER_NANOFLANN_INCLUDE_DIR the kd-tree tests check that they really compiled against that copy.
if(FEELER_NANOFLANN_INCLUDE_DIR)
  file(STRINGS ${FEELER_NANOFLANN_INCLUDE_DIR}/nanoflann.hpp _nf REGEX "^#define NANOFLANN_VERSION 0x")
  string(REGEX MATCH "0x[0-9A-Fa-f]+" _nf_version "${_nf}")
  # test_nanoflann: only the sources that build a kd-tree, so a check against another release is quick.
  feeler_add_doctest(test_nanoflann cloud/neighbor_count_test.cpp memory/index_conformance.cpp persistence/journal.cpp
                     memory/spread.cpp planner/scoring.cpp)
  foreach(_t test_memory test_cloud test_nanoflann)
    target_compile_definitions(${_t} PRIVATE FEELER_EXPECTED_NANOFLANN_VERSION=${_nf_version})
  endforeach()
endif()

if(FEELER_HEADER_TESTS)
  feeler_add_header_tests()
endif()

# Configure looks only for what is enabled, and says so in one line per optional part (a configure of its own, no
# compile: a few seconds).
add_test(NAME configure_output
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBINARY=${CMAKE_CURRENT_BINARY_DIR}/configure_output
                 -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/configure_output.cmake)

# The folder rules of docs/decisions.md ("Folders") hold for every include under include/feeler; the checker
# fails on the planted tree in folder_rules/planted/ with exactly the violations it lists, and refuses a table
# whose edges form a cycle. Python's standard library only: a second or so, no compile.
find_program(FEELER_PYTHON3 NAMES python3 HINTS /usr/bin)
if(FEELER_PYTHON3)
  set(_check ${FEELER_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_folders --rules ${PROJECT_SOURCE_DIR}/docs/decisions.md)
  add_test(NAME folder_rules COMMAND ${_check} --include ${PROJECT_SOURCE_DIR}/include)
  add_test(NAME folder_rules.planted_violation
           COMMAND ${_check} --include ${CMAKE_CURRENT_SOURCE_DIR}/folder_rules/planted/include
                   --expect ${CMAKE_CURRENT_SOURCE_DIR}/folder_rules/planted/expected.txt)
  add_test(NAME folder_rules.cycle COMMAND ${FEELER_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_folders
           --rules ${CMAKE_CURRENT_SOURCE_DIR}/folder_rules/cycle.md --include ${PROJECT_SOURCE_DIR}/include)
  set_tests_properties(folder_rules.cycle PROPERTIES PASS_REGULAR_EXPRESSION "form a cycle: cloud -> memory -> cloud")
endif()
feeler_add_compile_fail_tests()
