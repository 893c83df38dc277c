# Each example folder with a CMakeLists.txt is added (consumer/ is a separate project that
# finds an installed feeler; the install test builds it).
file(GLOB _feeler_example_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _feeler_example_dirs)
foreach(_dir IN LISTS _feeler_example_dirs)
  if(NOT _dir STREQUAL "consumer" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()

# The program scripts/demo runs. The field-trial demo replaces the quickstart here when it lands.
if(NOT TARGET feeler_demo)
  add_executable(feeler_demo quickstart/quickstart.cpp)
  feeler_project_target(feeler_demo)
  set_target_properties(feeler_demo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
