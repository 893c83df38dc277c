# Test helpers: doctest executables, one translation unit per public header, and tests that a
# type which is not a PointCloud is rejected at compile time with a readable message.

# feeler_add_doctest(name sources...): a doctest binary registered as one ctest test.
# Tests that need ../shared/data find it through FEELER_SHARED_DIR (they skip when absent).
function(feeler_add_doctest name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:feeler_doctest_main>)
  # One translation unit per binary: the library's templates and the simulator are compiled once, not once per file.
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  target_link_libraries(${name} PRIVATE doctest::doctest)
  feeler_project_target(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  get_filename_component(_shared ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
  target_compile_definitions(${name} PRIVATE FEELER_SHARED_DIR="${_shared}")
  if(FEELER_SANITIZE)
    target_compile_definitions(${name} PRIVATE FEELER_TEST_EACH_MODEL_ONCE  # tests/support/cloud_fixtures.hpp
                                                 FEELER_TEST_SANITIZER_PASS)   # tests/agent/scene_check.cpp
  endif()
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# Every public header compiles on its own: one generated .cpp per header, each checked by a compiler run of its own
# without code generation (-fsyntax-only: a header check needs no object file), under clang++ when it is installed
# (it parses these headers about 1.4x faster than g++; both read the same libstdc++, so a missing include fails
# under either). Forwarding headers left at old paths are one #include of a checked header and are skipped.
function(feeler_add_header_tests)
  find_program(FEELER_HEADER_CHECK_CXX NAMES clang++-14 clang++ DOC "Compiler for the header checks")
  set(_cxx ${CMAKE_CXX_COMPILER})
  if(FEELER_HEADER_CHECK_CXX)
    set(_cxx ${FEELER_HEADER_CHECK_CXX})
  endif()
  set(_includes -I${PROJECT_SOURCE_DIR}/include)
  foreach(_dep Eigen3::Eigen nanoflann::nanoflann doctest::doctest)  # feeler/testing/ includes doctest
    get_target_property(_dirs ${_dep} INTERFACE_INCLUDE_DIRECTORIES)
    foreach(_dir IN LISTS _dirs)
      if(_dir AND NOT _dir IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)  # -isystem /usr/include breaks include_next
        list(APPEND _includes -isystem ${_dir})
      endif()
    endforeach()
  endforeach()
  file(GLOB_RECURSE _headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/feeler/*.hpp)
  set(_stamps)
  foreach(_h IN LISTS _headers)
    file(STRINGS ${PROJECT_SOURCE_DIR}/include/${_h} _forwarding REGEX "This forwarding header" LIMIT_COUNT 1)
    if(_forwarding)
      continue()
    endif()
    string(MAKE_C_IDENTIFIER ${_h} _id)
    set(_src ${CMAKE_CURRENT_BINARY_DIR}/headers/${_id}.cpp)
    set(_stamp ${CMAKE_CURRENT_BINARY_DIR}/headers/${_id}.checked)
    file(CONFIGURE OUTPUT ${_src} CONTENT "#include <${_h}>\n#include <${_h}>  // twice: include guards hold\n")
    add_custom_command(OUTPUT ${_stamp}
      COMMAND ${_cxx} -std=c++20 -fsyntax-only -Wall -Wextra -Wpedantic -Werror ${_includes}
              -MD -MF ${_stamp}.d -MT ${_stamp} ${_src}
      COMMAND ${CMAKE_COMMAND} -E touch ${_stamp}
      DEPENDS ${_src} DEPFILE ${_stamp}.d VERBATIM
      COMMENT "Header check ${_h}")
    list(APPEND _stamps ${_stamp})
  endforeach()
  add_custom_target(feeler_header_selfcontained ALL DEPENDS ${_stamps})
  list(LENGTH _stamps _n)
  get_filename_component(_name ${_cxx} NAME)
  feeler_optional_part("header checks" "ON (${_n} headers, each compiled alone with ${_name})")
endfunction()

# Each tests/compile_fail/*.cpp must fail to compile and name the concept in the diagnostic
# (PointCloud, or the texts of a first-line "// expect: <text> && <text>" comment);
# compile_fail/ok_*.cpp are positive controls that must compile (so the harness itself can fail).
#
# The cases built on compile_fail/slots.hpp (the agent and a model of every slot) read it precompiled: parsing
# the agent was about 3 of their 4.5 s under g++. The prelude is what their first include reads anyway, and each
# case is still a compiler run of its own. compile_fail.prelude precompiles it once per build (a ctest fixture).
function(feeler_add_compile_fail_tests)
  set(_includes ${PROJECT_SOURCE_DIR}/include$<SEMICOLON>${EIGEN3_INCLUDE_DIR})
  set(_prelude ${CMAKE_CURRENT_BINARY_DIR}/compile_fail/slots_prelude.hpp)
  file(CONFIGURE OUTPUT ${_prelude} CONTENT "#include \"${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/slots.hpp\"\n")
  set(_check -DCXX=${CMAKE_CXX_COMPILER} -DCXX_ID=${CMAKE_CXX_COMPILER_ID} -DINCLUDES=${_includes})
  add_test(NAME compile_fail.prelude
    COMMAND ${CMAKE_COMMAND} ${_check} -DPRECOMPILE=${_prelude} -P ${PROJECT_SOURCE_DIR}/cmake/FeelerCompileCheck.cmake)
  set_tests_properties(compile_fail.prelude PROPERTIES FIXTURES_SETUP compile_fail_prelude)
  file(GLOB _cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp)
  foreach(_case IN LISTS _cases)
    get_filename_component(_name ${_case} NAME_WE)
    if(_name MATCHES "^ok_")
      set(_expect compiles)
    else()
      # A first line "// expect: <text>" names the text gcc's diagnostic must contain (default: PointCloud); a
      # line "// expect-clang: <text>" after it, clang's, where the two compilers word it differently.
      # Read one line at a time: a needle may hold an unbalanced "[", which would keep a CMake list from splitting.
      file(STRINGS ${_case} _first LIMIT_COUNT 1)
      file(STRINGS ${_case} _clang LIMIT_COUNT 1 REGEX "^// expect-clang: ")
      set(_expect "fails:PointCloud")
      if(_clang MATCHES "^// expect-clang: (.+)$" AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        set(_expect "fails:${CMAKE_MATCH_1}")
      elseif(_first MATCHES "^// expect: (.+)$")
        set(_expect "fails:${CMAKE_MATCH_1}")
      endif()
    endif()
    file(STRINGS ${_case} _on_slots REGEX "^#include \"slots[.]hpp\"" LIMIT_COUNT 1)
    set(_with_prelude "")
    if(_on_slots)
      set(_with_prelude -DPRELUDE=${_prelude})
    endif()
    add_test(NAME compile_fail.${_name}
      COMMAND ${CMAKE_COMMAND} ${_check} -DSOURCE=${_case} -DEXPECT=${_expect} ${_with_prelude}
        -P ${PROJECT_SOURCE_DIR}/cmake/FeelerCompileCheck.cmake)
    if(_on_slots)
      set_tests_properties(compile_fail.${_name} PROPERTIES FIXTURES_REQUIRED compile_fail_prelude)
    endif()
  endforeach()
endfunction()
