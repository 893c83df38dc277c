# The field-trial demo (scripts/demo runs it): paper section III in simulation.
add_executable(feeler_demo feeler_demo.cpp)
feeler_project_target(feeler_demo)
set_target_properties(feeler_demo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
find_package(Threads REQUIRED)
target_link_libraries(feeler_demo PRIVATE Threads::Threads)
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
  # The longest test (3.5 min under the sanitizers): started first, so the others run beside it. Its first run's
  # figures are what demo_figures_text_inside checks.
  set_tests_properties(example.field_trial_deterministic PROPERTIES COST 1000 FIXTURES_SETUP field_trial_quick_run)

  # The figures' tick rule against hand-computed ticks.
  feeler_add_doctest(test_field_trial_svg svg_ticks_test.cpp)
  target_include_directories(test_field_trial_svg PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

  # Every text of every figure inside its canvas, rendered by rsvg-convert (skipped when it is not installed).
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_Interpreter_FOUND)
    add_test(NAME demo_figures_text_inside
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_text_inside.py
                     ${CMAKE_CURRENT_BINARY_DIR}/determinism/a)
    set_tests_properties(demo_figures_text_inside PROPERTIES FIXTURES_REQUIRED field_trial_quick_run SKIP_RETURN_CODE 77)
    # Every number the docs quote from the default run, against the committed results.json; and the checker itself.
    add_test(NAME demo_results_text COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_results_text.py)
    add_test(NAME demo_results_text_checker
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_results_text_test.py)
  endif()

  # The default run itself (about 150 s of CPU on two threads), against the committed results.json. Not under the
  # sanitizers (an hour there); the plain pass runs it. scripts/test leaves it to --default-run (CI passes it).
  if(FEELER_DEMO_DEFAULT_RUN AND NOT FEELER_SANITIZE)
    # The committed run comes from a target without FMA. With FMA (-march=x86-64-v3, -march=native) Eigen's
    # products fuse through intrinsics (pmadd), which -ffp-contract=off does not reach, and the run differs.
    include(CheckCXXSourceCompiles)
    unset(FEELER_TARGET_WITHOUT_FMA CACHE)  # the flags may have changed since the last configure
    set(CMAKE_REQUIRED_QUIET ON)
    set(_no_fma_source "#ifdef __FMA__\n#error FMA\n#endif\nint main() { return 0; }")
    check_cxx_source_compiles("${_no_fma_source}" FEELER_TARGET_WITHOUT_FMA)
    unset(CMAKE_REQUIRED_QUIET)
    set(_fma_note "")
    set(_fma_part "")
    if(NOT FEELER_TARGET_WITHOUT_FMA)
      set(_fma_note "this target has FMA, which Eigen uses whatever -ffp-contract says: add -mno-fma to compare")
      set(_fma_part "; ${_fma_note}")
    endif()
    add_test(NAME demo_default_run_matches_committed
             COMMAND ${CMAKE_COMMAND} -DDEMO=$<TARGET_FILE:feeler_demo> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/default_run
                     -DCOMMITTED=${PROJECT_SOURCE_DIR}/docs/results/results.json "-DNOTE=${_fma_note}" -P
                     ${CMAKE_CURRENT_SOURCE_DIR}/default_run_matches.cmake)
    set_tests_properties(demo_default_run_matches_committed PROPERTIES COST 2000 PROCESSORS 2)
    feeler_optional_part("demo default run" "ON (10 seeds against docs/results/results.json${_fma_part})")
  elseif(NOT FEELER_SANITIZE)
    feeler_optional_part("demo default run" "OFF (FEELER_DEMO_DEFAULT_RUN=OFF: scripts/test --default-run turns it on)")
  endif()
endif()
