# The `feeler` Python module (pybind11) and its tests. FEELER_WITH_PYTHON: AUTO builds it when pybind11 and
# Python 3 with NumPy are found, ON fails without them, OFF skips it.
set(FEELER_WITH_PYTHON AUTO CACHE STRING "Build the Python bindings in examples/python (ON, OFF, AUTO)")
set_property(CACHE FEELER_WITH_PYTHON PROPERTY STRINGS ON OFF AUTO)
option(FEELER_PYTHON_PIP_TEST "Also test `pip install ./examples/python` in a venv (compiles the module again)" OFF)

if(FEELER_WITH_PYTHON STREQUAL "OFF")
  feeler_optional_part("Python bindings" "OFF (FEELER_WITH_PYTHON=OFF)")
  return()
endif()
if(FEELER_SANITIZE)
  # A sanitized extension needs the sanitizer runtime preloaded into python: not worth the surprise.
  feeler_optional_part("Python bindings" "OFF (not built under FEELER_SANITIZE)")
  return()
endif()

# The first python3 on PATH may be a pyenv or conda one without numpy; Debian's has python3-numpy. Prefer the
# first that imports numpy, unless the user named one.
if(NOT Python3_EXECUTABLE)
  find_program(_feeler_path_python python3)
  foreach(_candidate IN ITEMS ${_feeler_path_python} /usr/bin/python3)
    execute_process(COMMAND ${_candidate} -c "import numpy" RESULT_VARIABLE _feeler_numpy_rc OUTPUT_QUIET ERROR_QUIET)
    if(_feeler_numpy_rc EQUAL 0)
      set(Python3_EXECUTABLE ${_candidate} CACHE FILEPATH "Python 3 interpreter for the bindings")
      break()
    endif()
  endforeach()
endif()
feeler_quiet_begin()
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
feeler_quiet_end()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  set(_feeler_missing "Python 3 with Development.Module and NumPy (python3-dev python3-numpy): ${Python3_FOUND}, "
                      "pybind11 (pybind11-dev): ${pybind11_FOUND}")
  if(FEELER_WITH_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "feeler: FEELER_WITH_PYTHON=ON but ${_feeler_missing}")
  endif()
  feeler_optional_part("Python bindings" "OFF (${_feeler_missing})")
  return()
endif()

# One translation unit per component, so they compile in parallel and a change rebuilds one.
set(FEELER_PYTHON_SOURCES src/module.cpp src/cloud.cpp src/descriptor.cpp src/memory.cpp src/planner.cpp src/sim.cpp
                           src/agent.cpp src/merge.cpp)
feeler_quiet_begin()  # pybind11's compiler checks
pybind11_add_module(feeler_python MODULE NO_EXTRAS ${FEELER_PYTHON_SOURCES})
feeler_project_target(feeler_python)
set_target_properties(feeler_python PROPERTIES OUTPUT_NAME feeler
                                               LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/module)
# -O2 and no LTO (NO_EXTRAS): the bindings are thin, their compile time is not. A checking build (scripts/test)
# takes -O1: its tests check what the module returns, not how fast (agent.cpp: 38 -> 31 s).
if(FEELER_CHECK_BUILD)
  target_compile_options(feeler_python PRIVATE $<$<CONFIG:Release>:-O1>)
else()
  target_compile_options(feeler_python PRIVATE $<$<CONFIG:Release>:-O2>)
endif()
feeler_quiet_end()

set(_feeler_python_tests "")
# The golden outputs the Python tests compare with, written by the library itself.
add_executable(feeler_python_golden golden/write_golden.cpp)
feeler_project_target(feeler_python_golden)
if(FEELER_CHECK_BUILD)
  target_compile_options(feeler_python_golden PRIVATE -O1)
endif()

if(FEELER_BUILD_TESTS)
  set(_golden ${CMAKE_CURRENT_BINARY_DIR}/golden.json)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _feeler_pytest_rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT _feeler_pytest_rc EQUAL 0)
    set(_feeler_python_tests ", tests skipped: no pytest for it (python3-pytest)")
  else()
    add_test(NAME python_bindings
             COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE}
                     -DGOLDEN_PROGRAM=$<TARGET_FILE:feeler_python_golden> -DGOLDEN=${_golden}
                     -DMODULE_DIR=$<TARGET_FILE_DIR:feeler_python>
                     -DTESTS=${CMAKE_CURRENT_SOURCE_DIR}/tests -P ${CMAKE_CURRENT_SOURCE_DIR}/run_tests.cmake)
    set_tests_properties(python_bindings PROPERTIES TIMEOUT 120)
    # pip install from a venv that cannot see pybind11 and numpy: refused before compiling, naming both remedies
    # (a few seconds, no network; the install that compiles is python_pip_install below).
    add_test(NAME python_pip_refusal
             COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DPACKAGE=${CMAKE_CURRENT_SOURCE_DIR}
                     -DVENV=${CMAKE_CURRENT_BINARY_DIR}/venv-without-packages
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/run_pip_refusal.cmake)
    set_tests_properties(python_pip_refusal PROPERTIES TIMEOUT 120)
    if(FEELER_PYTHON_PIP_TEST)
      add_test(NAME python_pip_install
               COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE}
                       -DGOLDEN_PROGRAM=$<TARGET_FILE:feeler_python_golden> -DGOLDEN=${_golden}
                       -DPACKAGE=${CMAKE_CURRENT_SOURCE_DIR} -DVENV=${CMAKE_CURRENT_BINARY_DIR}/venv
                       -DTESTS=${CMAKE_CURRENT_SOURCE_DIR}/tests -P ${CMAKE_CURRENT_SOURCE_DIR}/run_pip_install.cmake)
      # It compiles the module again: 5 CPU minutes, 13.5 minutes on one shared core.
      set_tests_properties(python_pip_install PROPERTIES TIMEOUT 1800)
    endif()
  endif()
  # The teaching walk-through runs with or without matplotlib (it then says it draws nothing).
  add_test(NAME python_teach
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=$<TARGET_FILE_DIR:feeler_python>
                   ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/teach.py --out ${CMAKE_CURRENT_BINARY_DIR}/teach)
  set_tests_properties(python_teach PROPERTIES TIMEOUT 120)
  # The whole loop from Python on the simulated robot (draws only with matplotlib).
  add_test(NAME python_simulated_robot
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=$<TARGET_FILE_DIR:feeler_python>
                   ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/simulated_robot.py
                   --out ${CMAKE_CURRENT_BINARY_DIR}/simulated_robot)
  set_tests_properties(python_simulated_robot PROPERTIES TIMEOUT 120)
endif()
feeler_optional_part("Python bindings" "ON (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION}${_feeler_python_tests})")
