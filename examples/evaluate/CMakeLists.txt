# feeler_evaluate (every built-in descriptor on your labelled segments), feeler_sim_segments (a simulated
# segment set to try it on) and feeler_segment_stats (how a segment set was sensed and cut).
add_executable(feeler_evaluate feeler_evaluate.cpp)
feeler_project_target(feeler_evaluate)
add_executable(feeler_sim_segments feeler_sim_segments.cpp)
feeler_project_target(feeler_sim_segments)
add_executable(feeler_segment_stats feeler_segment_stats.cpp)
feeler_project_target(feeler_segment_stats)
if(FEELER_BUILD_TESTS)
  add_test(NAME example.evaluate
           COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:feeler_sim_segments> -DEVALUATE=$<TARGET_FILE:feeler_evaluate>
                   -DSTATS=$<TARGET_FILE:feeler_segment_stats>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run -P ${CMAKE_CURRENT_SOURCE_DIR}/check_json.cmake)
  feeler_add_doctest(test_evaluate test_segments.cpp test_choose_by_site.cpp test_online.cpp)
endif()
