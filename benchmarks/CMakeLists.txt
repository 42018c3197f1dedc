find_package(benchmark REQUIRED)

# rtlplan_add_benchmark(name source... DEPS ...)
function(rtlplan_add_benchmark name)
  cmake_parse_arguments(B "" "" "DEPS" ${ARGN})
  add_executable(${name} ${B_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${B_DEPS} benchmark::benchmark rtlplan::alloc_counter)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE RTLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  rtlplan_set_warnings(${name})
endfunction()

rtlplan_add_benchmark(ltl_benchmark ltl_benchmark.cc DEPS rtlplan::logic)
rtlplan_add_benchmark(translate_benchmark translate_benchmark.cc DEPS rtlplan::automata)
