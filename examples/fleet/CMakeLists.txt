# The fleet adapter: robots sharing one experience over MQTT (libmosquitto; Debian's libmosquitto-dev and the
# mosquitto broker for the test). FEELER_WITH_FLEET: AUTO builds it when libmosquitto is found, ON requires it.
set(FEELER_WITH_FLEET AUTO CACHE STRING "Build the MQTT fleet example and its test (ON, OFF, AUTO)")
set_property(CACHE FEELER_WITH_FLEET PROPERTY STRINGS ON OFF AUTO)
if(FEELER_WITH_FLEET STREQUAL "OFF")
  feeler_optional_part("fleet example (MQTT)" "OFF (FEELER_WITH_FLEET=OFF)")
  return()
endif()
if(FEELER_SANITIZE)
  # A test of crashes by SIGKILL across processes and a broker; the sanitizer passes cover the code it reuses.
  feeler_optional_part("fleet example (MQTT)" "OFF (not built under FEELER_SANITIZE)")
  return()
endif()
if(NOT UNIX)
  feeler_optional_part("fleet example (MQTT)" "OFF (POSIX only)")
  return()
endif()

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(FEELER_MOSQUITTO QUIET IMPORTED_TARGET libmosquitto)
endif()
if(TARGET PkgConfig::FEELER_MOSQUITTO)
  set(_feeler_mosquitto PkgConfig::FEELER_MOSQUITTO)
else()
  find_path(FEELER_MOSQUITTO_INCLUDE mosquitto.h)
  find_library(FEELER_MOSQUITTO_LIBRARY mosquitto)
  if(FEELER_MOSQUITTO_INCLUDE AND FEELER_MOSQUITTO_LIBRARY)
    add_library(feeler_mosquitto INTERFACE)
    target_include_directories(feeler_mosquitto INTERFACE ${FEELER_MOSQUITTO_INCLUDE})
    target_link_libraries(feeler_mosquitto INTERFACE ${FEELER_MOSQUITTO_LIBRARY})
    set(_feeler_mosquitto feeler_mosquitto)
  endif()
endif()
if(NOT _feeler_mosquitto)
  if(FEELER_WITH_FLEET STREQUAL "ON")
    message(FATAL_ERROR "FEELER_WITH_FLEET=ON but libmosquitto was not found (Debian: libmosquitto-dev)")
  endif()
  feeler_optional_part("fleet example (MQTT)" "OFF (libmosquitto not found; Debian: libmosquitto-dev)")
  return()
endif()
find_package(Threads REQUIRED)
feeler_optional_part("fleet example (MQTT)" "ON")

add_executable(feeler_fleet_robot feeler_fleet_robot.cpp)
target_link_libraries(feeler_fleet_robot PRIVATE ${_feeler_mosquitto} Threads::Threads)
feeler_project_target(feeler_fleet_robot)

if(FEELER_BUILD_TESTS)
  # The replica's merge and the message codec, in process: no broker needed.
  add_executable(test_fleet test_fleet.cpp)
  target_link_libraries(test_fleet PRIVATE doctest::doctest)
  feeler_project_target(test_fleet)
  add_test(NAME test_fleet COMMAND test_fleet)
  # Bad input gets a clear refusal before anything is opened or connected.
  add_test(NAME example.fleet_robot_bad_name COMMAND feeler_fleet_robot --name a/b --journal x.journal)
  set_tests_properties(example.fleet_robot_bad_name PROPERTIES PASS_REGULAR_EXPRESSION "it is a topic level")
  add_test(NAME example.fleet_robot_bad_crash
           COMMAND feeler_fleet_robot --name a --journal ${CMAKE_CURRENT_BINARY_DIR}/bad_crash.journal
                   --crash-at later:1)
  set_tests_properties(example.fleet_robot_bad_crash PROPERTIES PASS_REGULAR_EXPRESSION "--crash-at wants ack:N")

  # Three robot processes and a private broker; skipped (77) when the mosquitto broker or python3 is absent.
  find_program(FEELER_MOSQUITTO_BROKER mosquitto PATHS /usr/sbin /usr/local/sbin)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_Interpreter_FOUND)
    add_test(NAME fleet_three_robots
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fleet_three_robots.py
                     --robot $<TARGET_FILE:feeler_fleet_robot> --broker "${FEELER_MOSQUITTO_BROKER}"
                     --work ${CMAKE_CURRENT_BINARY_DIR}/three_robots)
    set_tests_properties(fleet_three_robots PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
  else()
    message(STATUS "feeler: fleet_three_robots not registered: python3 not found")
  endif()
endif()
