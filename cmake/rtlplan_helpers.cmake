# Helpers shared by every module: one target per module, warnings, tests.

# Warnings for our own code (dependencies come in as system headers).
function(rtlplan_set_warnings target)
  # C++ only: the C that idlc generates (the bridge's message types) is not ours.
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Woverloaded-virtual -Wimplicit-fallthrough -Wcast-qual -Wformat=2>)
  if(RTLPLAN_WERROR)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
  endif()
endfunction()

# rtlplan_add_module(NAME name SOURCES ... [DEPS ...] [PRIVATE_DEPS ...])
# Defines rtlplan_<name>, its alias rtlplan::<name>, installs and exports it.
function(rtlplan_add_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target rtlplan_${M_NAME})
  add_library(${target} ${M_SOURCES})
  add_library(rtlplan::${M_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${M_NAME} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  rtlplan_set_warnings(${target})
  install(TARGETS ${target} EXPORT rtlplanTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  # Remember the public headers so that each can be compiled on its own.
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h)
  set_property(GLOBAL APPEND PROPERTY RTLPLAN_PUBLIC_HEADERS ${headers})
  set_property(GLOBAL APPEND PROPERTY RTLPLAN_MODULE_TARGETS ${target})
endfunction()

# rtlplan_optimised_label(label out): the label of a test that also runs on the release
# build in `make test` (ctest -L optimised there): "<label>+optimised", so that -L <label>
# still selects it (one label, as gtest_discover_tests passes labels without lists).
function(rtlplan_optimised_label label out)
  set(${out} "${label}+optimised" PARENT_SCOPE)
endfunction()

# rtlplan_add_test(NAME name LABEL label SOURCES ... [DEPS ...] [BOTH_BUILDS])
# One GoogleTest executable; each TEST becomes a ctest entry carrying LABEL. BOTH_BUILDS:
# the release build runs it too (`make test`, target optimised-suite; the closed loop and
# what it is made of: docs/architecture.md §10).
function(rtlplan_add_test)
  cmake_parse_arguments(T "BOTH_BUILDS" "NAME;LABEL" "SOURCES;DEPS" ${ARGN})
  if(NOT RTLPLAN_BUILD_TESTS)
    return()
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_DEPS} rtlplan::testing GTest::gtest GTest::gmock)
  rtlplan_set_warnings(${T_NAME})
  set(label ${T_LABEL})
  if(T_BOTH_BUILDS)
    rtlplan_optimised_label(${T_LABEL} label)
    set_property(GLOBAL APPEND PROPERTY RTLPLAN_OPTIMISED_TARGETS ${T_NAME})
  endif()
  gtest_discover_tests(${T_NAME}
    PROPERTIES LABELS ${label}
    ENVIRONMENT "RTLPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_MODE PRE_TEST)
endfunction()
