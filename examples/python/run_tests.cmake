# ctest python_bindings: writes the golden outputs with the C++ program, then runs pytest against the built module.
# -DPYTHON -DGOLDEN_PROGRAM -DGOLDEN -DMODULE_DIR -DTESTS
execute_process(COMMAND ${GOLDEN_PROGRAM} ${GOLDEN} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the golden program failed (${rc})")
endif()
set(ENV{PYTHONPATH} ${MODULE_DIR})
set(ENV{FEELER_GOLDEN} ${GOLDEN})
set(ENV{FEELER_EXPECT_MODULE_DIR} ${MODULE_DIR})
execute_process(COMMAND ${PYTHON} -m pytest -q -p no:cacheprovider ${TESTS} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pytest failed (${rc})")
endif()
