find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# Three programs, one command: `rtlplan` runs the verbs on formulas, automata and
# specs and links only the light libraries (it starts in milliseconds); it execs
# `rtlplan-sim` for run and serve (the robot, MuJoCo, the dashboard) and
# `rtlplan-learn` for learn and demos (libtorch), installed next to it.
add_library(rtlplan_cli_common STATIC inputs.cc)
target_link_libraries(rtlplan_cli_common PUBLIC rtlplan::logic rtlplan::core CLI11::CLI11)
target_include_directories(rtlplan_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
rtlplan_set_warnings(rtlplan_cli_common)

add_executable(rtlplan main.cc ltl_command.cc translate_command.cc spec_command.cc)
target_link_libraries(rtlplan PRIVATE rtlplan_cli_common rtlplan::task rtlplan::spec
                      rtlplan::automata nlohmann_json::nlohmann_json)
rtlplan_set_warnings(rtlplan)
# `rtlplan sweep` and `rtlplan falsify` run the Python package (python/rtlplan/sweeps.py)
# with Debian's interpreter, found beside the program (the build tree or the install).
if(EXISTS /usr/bin/python3)
  set(rtlplan_cli_python /usr/bin/python3)
else()
  set(rtlplan_cli_python python3)
endif()
execute_process(COMMAND ${rtlplan_cli_python} -c
                "import sys; print('%d.%d' % sys.version_info[:2])"
                OUTPUT_VARIABLE rtlplan_cli_pyver OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT rtlplan_cli_pyver)
  set(rtlplan_cli_pyver 3)
endif()
target_compile_definitions(rtlplan PRIVATE
  RTLPLAN_PYTHON_EXECUTABLE="${rtlplan_cli_python}"
  RTLPLAN_PYTHON_INSTALL_DIR="lib/python${rtlplan_cli_pyver}/dist-packages")

add_executable(rtlplan-sim main_sim.cc run_command.cc serve_command.cc)
target_link_libraries(rtlplan-sim PRIVATE rtlplan_cli_common rtlplan::runtime rtlplan_dashboard)
# `rtlplan bridge` and `rtlplan sim-robot --dds`, when Cyclone DDS is there.
if(TARGET rtlplan::bridge)
  target_sources(rtlplan-sim PRIVATE bridge_command.cc)
  target_link_libraries(rtlplan-sim PRIVATE rtlplan::bridge)
  target_compile_definitions(rtlplan-sim PRIVATE RTLPLAN_HAVE_DDS=1)
endif()
rtlplan_set_warnings(rtlplan-sim)

add_executable(rtlplan-learn main_learn.cc learn_command.cc)
target_link_libraries(rtlplan-learn PRIVATE rtlplan_cli_common rtlplan::learn rtlplan::ds
                      nlohmann_json::nlohmann_json)
rtlplan_set_warnings(rtlplan-learn)

# `rtlplan` needs its helpers beside it.
add_dependencies(rtlplan rtlplan-sim rtlplan-learn)
install(TARGETS rtlplan rtlplan-sim rtlplan-learn EXPORT rtlplanTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
