# The serial antenna adapter: a POSIX (termios) driver, the reference firmware simulator, a
# demo program and the driver's tests over a pseudo-terminal. Linux/POSIX only; openpty needs -lutil.
if(NOT UNIX)
  return()
endif()

add_library(feeler_serial_antenna INTERFACE)
target_include_directories(feeler_serial_antenna INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(feeler_serial_antenna INTERFACE feeler::feeler util Threads::Threads)
find_package(Threads REQUIRED)

add_executable(feeler_serial_antenna_demo feeler_serial_antenna.cpp)
target_link_libraries(feeler_serial_antenna_demo PRIVATE feeler_serial_antenna)
feeler_project_target(feeler_serial_antenna_demo)

if(FEELER_BUILD_TESTS)
  add_executable(test_serial_antenna test_serial_antenna.cpp)  # own main: skips without ptys
  target_link_libraries(test_serial_antenna PRIVATE feeler_serial_antenna doctest::doctest)
  feeler_project_target(test_serial_antenna)
  add_test(NAME test_serial_antenna COMMAND test_serial_antenna)
  # A hang fails here, not in the code; exit 77 means "no pseudo-terminals here", reported as skipped.
  set_tests_properties(test_serial_antenna PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
  add_test(NAME example.serial_antenna COMMAND feeler_serial_antenna_demo)
  set_tests_properties(example.serial_antenna PROPERTIES PASS_REGULAR_EXPRESSION "blocked at 0.400 m" SKIP_RETURN_CODE 77)
endif()
