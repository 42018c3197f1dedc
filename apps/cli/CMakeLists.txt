find_package(CLI11 REQUIRED)

find_package(nlohmann_json REQUIRED)

add_executable(rtlplan main.cc inputs.cc ltl_command.cc translate_command.cc spec_command.cc
               learn_command.cc run_command.cc
               serve_command.cc)
target_link_libraries(rtlplan PRIVATE rtlplan::task rtlplan::spec rtlplan::automata rtlplan::logic rtlplan::learn rtlplan::ds rtlplan::runtime rtlplan_dashboard
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
rtlplan_set_warnings(rtlplan)
install(TARGETS rtlplan EXPORT rtlplanTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
