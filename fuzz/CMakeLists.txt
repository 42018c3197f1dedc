# libFuzzer targets; configure with the `fuzz` preset (clang) and run `make fuzz`.
# Each is also replayed on its corpus in every build (tests/CMakeLists.txt).
set(RTLPLAN_FUZZ_TARGETS
    "ltl_parse|rtlplan::automata rtlplan::logic"
    "hoa_read|rtlplan::automata rtlplan::logic"
    "spec_load|rtlplan::task rtlplan::spec"
    "timeline_load|rtlplan::spec"
    "scenario_load|rtlplan::runtime"
    "scene_load|rtlplan::runtime rtlplan::sim"
    "npy_read|rtlplan::ds"
    "model_sidecar|rtlplan::ds"
    "demo_recipe|rtlplan::learn")
# The dashboard's command checker, when the apps are built.
if(TARGET rtlplan_dashboard)
  list(APPEND RTLPLAN_FUZZ_TARGETS
       "dashboard_command|rtlplan_dashboard rtlplan::runtime nlohmann_json::nlohmann_json"
       "recording_read|rtlplan::runtime nlohmann_json::nlohmann_json")
endif()
find_package(nlohmann_json REQUIRED)
foreach(entry ${RTLPLAN_FUZZ_TARGETS})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 deps)
  separate_arguments(deps)
  add_executable(${name}_fuzzer ${name}_fuzzer.cc)
  target_link_libraries(${name}_fuzzer PRIVATE ${deps})
  target_compile_definitions(${name}_fuzzer PRIVATE RTLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
