# A separate project that uses an installed feeler, as a user's robot code would, and tests a descriptor of its
# own with the installed conformance suite (feeler/testing/, which needs the user's doctest).
cmake_minimum_required(VERSION 3.20)
project(feeler_consumer LANGUAGES CXX)
find_package(feeler 0.1 REQUIRED)
add_executable(feeler_consumer main.cpp)
target_link_libraries(feeler_consumer PRIVATE feeler::feeler)
find_package(doctest REQUIRED)
add_executable(feeler_consumer_conformance conformance.cpp)
target_link_libraries(feeler_consumer_conformance PRIVATE feeler::feeler doctest::doctest)
