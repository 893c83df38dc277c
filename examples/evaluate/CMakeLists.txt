# feeler_evaluate (every built-in descriptor on your labelled segments) and feeler_sim_segments (a simulated
# segment set to try it on).
add_executable(feeler_evaluate feeler_evaluate.cpp)
feeler_project_target(feeler_evaluate)
add_executable(feeler_sim_segments feeler_sim_segments.cpp)
feeler_project_target(feeler_sim_segments)
if(FEELER_BUILD_TESTS)
  add_test(NAME example.evaluate
           COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:feeler_sim_segments> -DEVALUATE=$<TARGET_FILE:feeler_evaluate>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run -P ${CMAKE_CURRENT_SOURCE_DIR}/check_json.cmake)
  feeler_add_doctest(test_evaluate test_segments.cpp test_online.cpp)
endif()
