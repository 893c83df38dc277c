# ctest python_pip_refusal: pip install from a venv that cannot see pybind11 and numpy (here one made without
# --system-site-packages, as a pyenv, conda or python.org interpreter's venv is) fails before compiling anything,
# with a message naming both remedies: a venv of Debian's python3, or pybind11 and numpy installed into this one.
# No network is needed: it is the message that is tested. -DPYTHON -DPACKAGE -DVENV
execute_process(COMMAND ${PYTHON} -c "import venv, ensurepip" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 0)
  message(STATUS "SKIPPED: python3 -m venv or ensurepip is unavailable (install python3-venv)")
  return()
endif()
file(REMOVE_RECURSE ${VENV})
execute_process(COMMAND ${PYTHON} -m venv ${VENV} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "python3 -m venv failed (${rc})")
endif()
string(TIMESTAMP t0 "%s")
execute_process(COMMAND ${VENV}/bin/pip install --no-build-isolation --no-deps --no-index ${PACKAGE}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(TIMESTAMP t1 "%s")
math(EXPR seconds "${t1} - ${t0}")
file(REMOVE_RECURSE ${VENV})
if(rc EQUAL 0)
  message(FATAL_ERROR "pip install succeeded in a venv without pybind11 and numpy:\n${out}")
endif()
foreach(needle IN ITEMS "feeler: cannot build: pybind11 and numpy are not importable by ${VENV}/bin/python"
                        "/usr/bin/python3 -m venv --system-site-packages VENV"
                        "${VENV}/bin/pip install pybind11 numpy")
  string(FIND "${out}${err}" "${needle}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "pip's failure does not say '${needle}':\n${out}\n${err}")
  endif()
endforeach()
message(STATUS "refused in ${seconds} s, naming both remedies")
