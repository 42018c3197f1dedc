# Header-only: DenseQp is a template over its capacity.
add_library(rtlplan_qp INTERFACE)
add_library(rtlplan::qp ALIAS rtlplan_qp)
set_target_properties(rtlplan_qp PROPERTIES EXPORT_NAME qp)
target_include_directories(rtlplan_qp INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rtlplan_qp INTERFACE rtlplan::core)
install(TARGETS rtlplan_qp EXPORT rtlplanTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
file(GLOB_RECURSE qp_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h)
set_property(GLOBAL APPEND PROPERTY RTLPLAN_PUBLIC_HEADERS ${qp_headers})
set_property(GLOBAL APPEND PROPERTY RTLPLAN_MODULE_TARGETS rtlplan_qp)

rtlplan_add_test(NAME qp_property_tests LABEL property BOTH_BUILDS
  SOURCES test/dense_qp_property_test.cc
  DEPS rtlplan::qp)
rtlplan_add_test(NAME qp_unit_tests LABEL unit BOTH_BUILDS
  SOURCES test/dense_qp_test.cc
  DEPS rtlplan::qp)
rtlplan_add_test(NAME qp_alloc_tests LABEL alloc BOTH_BUILDS
  SOURCES test/dense_qp_alloc_test.cc
  DEPS rtlplan::qp)
