# The PCL adapter (feeler_pcl.hpp), its parity tests against PCL and the feeler_pcl_decide
# program. Only here and in bench/*_pcl.cpp does feeler meet PCL; nothing is built without it.
if(NOT FEELER_HAVE_PCL)
  return()
endif()

add_library(feeler_pcl INTERFACE)
target_include_directories(feeler_pcl INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
# SYSTEM: PCL's headers warn under -Wall -Wextra -Wpedantic; feeler's own code still may not.
target_include_directories(feeler_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_compile_definitions(feeler_pcl INTERFACE ${PCL_DEFINITIONS})
target_link_libraries(feeler_pcl INTERFACE feeler::feeler ${PCL_LIBRARIES})
if(FEELER_SANITIZE)
  # Eigen switches to its offset "handmade" aligned malloc under ASan, while the distribution's PCL was
  # built with plain malloc: Eigen buffers crossing into libpcl would then be freed by the wrong function.
  target_compile_definitions(feeler_pcl INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

add_executable(feeler_pcl_decide feeler_pcl_decide.cpp)
target_link_libraries(feeler_pcl_decide PRIVATE feeler_pcl)
feeler_project_target(feeler_pcl_decide)

if(FEELER_BUILD_TESTS)
  feeler_add_doctest(test_pcl test_pcl_adapter.cpp test_pcl_parity.cpp test_pcl_calibration.cpp test_pcl_pcd.cpp)
  target_link_libraries(test_pcl PRIVATE feeler_pcl)
  add_test(NAME example.pcl_decide COMMAND feeler_pcl_decide
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # The simulated encounter is a rock: data set 1 holds rocks and walls, so the answer is known.
  set_tests_properties(example.pcl_decide PROPERTIES PASS_REGULAR_EXPRESSION "decision: not traversable")
endif()
