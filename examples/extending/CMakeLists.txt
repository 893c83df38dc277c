# "Write your own" examples: a descriptor (and, with the MemoryIndex concept, an index) of your own.
add_executable(feeler_custom_descriptor custom_descriptor.cpp)
feeler_project_target(feeler_custom_descriptor)
if(FEELER_BUILD_TESTS)
  add_test(NAME example.custom_descriptor COMMAND feeler_custom_descriptor)
  set_tests_properties(example.custom_descriptor PROPERTIES PASS_REGULAR_EXPRESSION "agent ready: memory of 37-value")
endif()
