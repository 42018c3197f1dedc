cmake_minimum_required(VERSION 3.25)
project(rtlplan VERSION 0.1.0 DESCRIPTION "Reactive temporal-logic planning and safe motion control"
        LANGUAGES CXX)

# Developer options default to ON only when rtlplan is the top-level project.
option(RTLPLAN_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(RTLPLAN_BUILD_BENCHMARKS "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(RTLPLAN_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(RTLPLAN_BUILD_APPS "Build the rtlplan command-line program" ON)
option(RTLPLAN_WERROR "Treat compiler warnings as errors" OFF)
option(RTLPLAN_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(RTLPLAN_BUILD_PYTHON "Build the Python package (needs pybind11-dev)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# GCC 12's loop distribution (-O3) reordered a store past another to the same place in the
# motion planner (docs/architecture.md §10); that code no longer has the pattern, and the
# pass stays off for GCC before 13 wherever else it might.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-fno-tree-loop-distribution)
endif()

include(GNUInstallDirs)
include(cmake/rtlplan_helpers.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(RTLPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests/support)
endif()

add_subdirectory(modules/core)
add_subdirectory(modules/plot)
add_subdirectory(modules/logic)
add_subdirectory(modules/automata)
add_subdirectory(modules/yaml)
add_subdirectory(modules/spec)
add_subdirectory(modules/task)
add_subdirectory(modules/qp)
add_subdirectory(modules/ds)
add_subdirectory(modules/motion)
add_subdirectory(modules/learn)
add_subdirectory(modules/control)
add_subdirectory(modules/sim)
add_subdirectory(modules/runtime)
add_subdirectory(modules/bridge)

if(RTLPLAN_BUILD_APPS)
  add_subdirectory(apps/dashboard)
  add_subdirectory(apps/cli)
endif()
if(RTLPLAN_BUILD_PYTHON AND NOT RTLPLAN_FUZZ)
  add_subdirectory(python)
endif()
if(RTLPLAN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(RTLPLAN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(RTLPLAN_FUZZ)
  add_subdirectory(fuzz)
endif()
if(RTLPLAN_BUILD_TESTS)
  add_subdirectory(tests)
  # What the release build runs in `make test` (ctest -L optimised): the tests marked
  # BOTH_BUILDS, the command line's transcripts, the Python package, and the examples
  # compared run by run with the dev build (docs/architecture.md §10).
  get_property(optimised_targets GLOBAL PROPERTY RTLPLAN_OPTIMISED_TARGETS)
  add_custom_target(optimised-suite)
  add_dependencies(optimised-suite ${optimised_targets})
  foreach(t rtlplan rtlplan-sim rtlplan-learn _rtlplan)
    if(TARGET ${t})
      add_dependencies(optimised-suite ${t})
    endif()
  endforeach()
endif()

# Installation: headers, libraries, and an exported package so that
# find_package(rtlplan) works from the installed tree.
include(CMakePackageConfigHelpers)
install(EXPORT rtlplanTargets NAMESPACE rtlplan:: FILE rtlplanTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rtlplan)
configure_package_config_file(cmake/rtlplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rtlplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rtlplan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rtlplanConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rtlplanConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/rtlplanConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rtlplan)
