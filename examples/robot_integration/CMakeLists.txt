# What a robot project writes to use feeler: its own frame type and antenna driver, a real depth
# frame, the Agent with a memory on disk, one decision and a short mission. CI builds and runs it;
# without ../shared/data/rgbd it says so and reports the test as skipped (exit 77).
add_executable(feeler_robot_integration main.cpp)
feeler_project_target(feeler_robot_integration)
get_filename_component(_feeler_rgbd ${PROJECT_SOURCE_DIR}/../shared/data/rgbd ABSOLUTE)
target_compile_definitions(feeler_robot_integration PRIVATE ROBOT_FRAME="${_feeler_rgbd}/kinect_grabber_frame.pcd")
if(FEELER_BUILD_TESTS)
  add_test(NAME example.robot_integration COMMAND feeler_robot_integration)
  set_tests_properties(example.robot_integration PROPERTIES
    PASS_REGULAR_EXPRESSION "decision: [a-z ]+, [a-z ]+ \\(.*scene unverified: ground not seen.*mission: [a-z ]+ after [0-9]+ steps" SKIP_RETURN_CODE 77)
endif()
