# Each example folder with a CMakeLists.txt is added (consumer/ is a separate project that
# finds an installed feeler; the install test builds it).
file(GLOB _feeler_example_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _feeler_example_dirs)
foreach(_dir IN LISTS _feeler_example_dirs)
  if(NOT _dir STREQUAL "consumer" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()

