# A user's project that builds against an installed rtlplan.
cmake_minimum_required(VERSION 3.25)
project(rtlplan_consumer LANGUAGES CXX)
find_package(rtlplan 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE rtlplan::logic rtlplan::core)
