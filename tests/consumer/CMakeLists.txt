# An outside project that finds an installed ezlift with find_package and links all three
# libraries. Built and run by tests/consumer/run_consumer_test.sh.
cmake_minimum_required(VERSION 3.16)
project(ezlift_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ezlift 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE ezlift::planner ezlift::meshes ezlift::geometry)
