# Helpers shared by every module: one target per module, warnings, tests.

# Warnings for our own code (dependencies come in as system headers).
function(rtlplan_set_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual
    -Wimplicit-fallthrough -Wcast-qual -Wformat=2)
  if(RTLPLAN_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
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

# rtlplan_add_test(NAME name LABEL label SOURCES ... [DEPS ...])
# One GoogleTest executable; each TEST becomes a ctest entry carrying LABEL.
function(rtlplan_add_test)
  cmake_parse_arguments(T "" "NAME;LABEL" "SOURCES;DEPS" ${ARGN})
  if(NOT RTLPLAN_BUILD_TESTS)
    return()
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_DEPS} rtlplan::testing GTest::gtest GTest::gmock)
  rtlplan_set_warnings(${T_NAME})
  gtest_discover_tests(${T_NAME}
    PROPERTIES LABELS ${T_LABEL}
    ENVIRONMENT "RTLPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_MODE PRE_TEST)
endfunction()
