# ctest configure_output: a configure with the examples, benchmarks and tests off looks for none of their
# packages (no PCL, OpenNI, VTK or MPI probe) and prints one "feeler: <part>: <state>" line per optional part.
# -DSOURCE -DBINARY -DGENERATOR
file(REMOVE_RECURSE ${BINARY})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BINARY} -G ${GENERATOR} -DFEELER_BUILD_EXAMPLES=OFF
                        -DFEELER_BUILD_BENCH=OFF -DFEELER_BUILD_TESTS=OFF -DFEELER_INSTALL=OFF
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(REMOVE_RECURSE ${BINARY})
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configure failed (${rc}):\n${out}\n${err}")
endif()
foreach(banned IN ITEMS PCL_ OpenNI VTK MPI libusb "Found flann" "Checking for module" "C compiler")
  string(FIND "${out}${err}" "${banned}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "configure with the examples off still prints '${banned}':\n${out}${err}")
  endif()
endforeach()
foreach(part IN ITEMS "PCL adapter" "Python bindings" "fleet example (MQTT)" "header checks"
                      "Faiss rows of bench_side_by_side_pcl")
  string(REPLACE "(" "\\(" part_re "${part}")
  string(REPLACE ")" "\\)" part_re "${part_re}")
  string(REGEX MATCHALL "-- feeler: ${part_re}: [^\n]*\n" lines "${out}")
  list(LENGTH lines n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "expected one line 'feeler: ${part}: ...', got ${n}:\n${out}")
  endif()
endforeach()
string(REGEX MATCHALL "-- feeler: " all "${out}")
list(LENGTH all n)
message(STATUS "configure with the examples off: ${n} feeler lines, none of the optional packages searched")
