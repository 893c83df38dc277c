# A separate project that uses an installed feeler, as a user's robot code would.
cmake_minimum_required(VERSION 3.20)
project(feeler_consumer LANGUAGES CXX)
find_package(feeler 0.1 REQUIRED)
add_executable(feeler_consumer main.cpp)
target_link_libraries(feeler_consumer PRIVATE feeler::feeler)
