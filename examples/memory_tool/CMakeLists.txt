# feeler_memory: the memory-file tool (info, verify, dump, relabel, forget, compact, merge).
add_executable(feeler_memory feeler_memory.cpp)
feeler_project_target(feeler_memory)
if(FEELER_BUILD_TESTS)
  # The program itself on a journal it makes: every command, verify's exit codes and its read-only promise.
  add_test(NAME example.memory_tool
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:feeler_memory> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_tool.cmake)
endif()
