# The field-trial demo (scripts/demo runs it): paper section III in simulation.
add_executable(feeler_demo feeler_demo.cpp)
feeler_project_target(feeler_demo)
set_target_properties(feeler_demo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
if(FEELER_BUILD_TESTS)
  # Same seed, same results.json: two quick runs compared byte for byte (one run under the sanitizers).
  if(FEELER_SANITIZE)
    set(_runs 1)
  else()
    set(_runs 2)
  endif()
  add_test(NAME example.field_trial_deterministic
           COMMAND ${CMAKE_COMMAND} -DDEMO=$<TARGET_FILE:feeler_demo> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/determinism
                   -DRUNS=${_runs} -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs.cmake)
  # The longest test (3.5 min under the sanitizers): started first, so the others run beside it.
  set_tests_properties(example.field_trial_deterministic PROPERTIES COST 1000)
endif()
