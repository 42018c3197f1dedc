find_package(CLI11 REQUIRED)

add_executable(rtlplan main.cc ltl_command.cc translate_command.cc)
target_link_libraries(rtlplan PRIVATE rtlplan::automata rtlplan::logic CLI11::CLI11)
rtlplan_set_warnings(rtlplan)
install(TARGETS rtlplan EXPORT rtlplanTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
