# rtlplan::testing: helpers shared by every test (property seeds, golden files,
# the allocation guard). Linked only into tests and benchmarks, never installed.
add_library(rtlplan_testing STATIC src/testing.cc src/alloc_counter.cc)
add_library(rtlplan::testing ALIAS rtlplan_testing)
target_include_directories(rtlplan_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(rtlplan_testing PUBLIC RTLPLAN_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
target_link_libraries(rtlplan_testing PUBLIC GTest::gtest GTest::gtest_main)
target_compile_features(rtlplan_testing PUBLIC cxx_std_20)
rtlplan_set_warnings(rtlplan_testing)

# The allocation counter alone, for benchmarks (no GoogleTest).
add_library(rtlplan_alloc_counter STATIC src/alloc_counter.cc)
add_library(rtlplan::alloc_counter ALIAS rtlplan_alloc_counter)
target_include_directories(rtlplan_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
rtlplan_set_warnings(rtlplan_alloc_counter)
