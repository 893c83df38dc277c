# ctest python_pip_install: the user's install on Debian 12, in a fresh venv in the build tree, then the same
# tests against the installed package, run from outside the source tree.
# -DPYTHON -DGOLDEN_PROGRAM -DGOLDEN -DPACKAGE -DVENV -DTESTS
execute_process(COMMAND ${PYTHON} -c "import venv, ensurepip" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 0)
  message(STATUS "SKIPPED: python3 -m venv or ensurepip is unavailable (install python3-venv)")
  return()
endif()
file(REMOVE_RECURSE ${VENV})
execute_process(COMMAND ${PYTHON} -m venv --system-site-packages ${VENV} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "python3 -m venv --system-site-packages failed (${rc})")
endif()
set(ENV{FEELER_BUILD_BASE} ${VENV}-build)  # setup.py's scratch files, out of the source tree
file(REMOVE_RECURSE $ENV{FEELER_BUILD_BASE})
file(MAKE_DIRECTORY $ENV{FEELER_BUILD_BASE})
execute_process(COMMAND ${VENV}/bin/pip install --no-build-isolation --no-deps --no-index -q ${PACKAGE}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pip install --no-build-isolation ${PACKAGE} failed (${rc})")
endif()
execute_process(COMMAND ${GOLDEN_PROGRAM} ${GOLDEN} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the golden program failed (${rc})")
endif()
set(ENV{FEELER_GOLDEN} ${GOLDEN})
set(ENV{FEELER_EXPECT_INSTALLED} 1)
execute_process(COMMAND ${VENV}/bin/python -m pytest -q -p no:cacheprovider ${TESTS} WORKING_DIRECTORY ${VENV}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pytest against the installed package failed (${rc})")
endif()
