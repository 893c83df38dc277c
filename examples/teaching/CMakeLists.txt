# The teaching course: numbered lessons a student reads in order (see README.md). Each one is a
# smoke test whose pass line only prints when the lesson's own checks held.
set(_feeler_lessons 01_point_clouds 02_descriptor 03_memory 04_haptic_plan 05_gist_gate 06_calibration)
foreach(_lesson IN LISTS _feeler_lessons)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_lesson}.cpp)
    continue()
  endif()
  add_executable(feeler_lesson_${_lesson} ${_lesson}.cpp)
  feeler_project_target(feeler_lesson_${_lesson})
  if(FEELER_BUILD_TESTS)
    add_test(NAME example.teaching.${_lesson} COMMAND feeler_lesson_${_lesson})
    set_tests_properties(example.teaching.${_lesson} PROPERTIES PASS_REGULAR_EXPRESSION "lesson [0-9]+ done"
                                                               FAIL_REGULAR_EXPRESSION "LESSON FAILED")
  endif()
endforeach()
