# Runs the demo's default run (10 seeds from seed 1) and fails unless its results.json is the committed one
# (docs/results/results.json, which the docs quote): a changed result fails until the file and the text follow.
execute_process(COMMAND ${DEMO} --jobs 2 --out ${OUT} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "feeler_demo's default run failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/results.json ${COMMITTED} RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  if(NOTE)  # why this build cannot match, when CMake knows
    message(FATAL_ERROR "the default run's results.json (${OUT}/results.json) differs from ${COMMITTED}: ${NOTE}")
  endif()
  message(FATAL_ERROR "the default run's results.json (${OUT}/results.json) differs from ${COMMITTED}: if the change "
                      "is meant, run scripts/results and update the numbers the docs quote (check_results_text.py "
                      "lists them)")
endif()
