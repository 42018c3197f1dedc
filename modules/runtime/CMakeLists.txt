find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

rtlplan_add_module(NAME runtime
  SOURCES src/scenario.cc src/scene_file.cc src/events.cc src/runner.cc src/recorder.cc src/report.cc
          src/tick_timer.cc
          src/recording.cc
  DEPS rtlplan::core rtlplan::plot rtlplan::yaml rtlplan::spec rtlplan::task rtlplan::motion rtlplan::ds rtlplan::control
       rtlplan::sim
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json)

rtlplan_add_test(NAME runtime_unit_tests LABEL unit BOTH_BUILDS
  SOURCES test/scenario_test.cc test/scene_file_test.cc test/recorder_test.cc
  DEPS rtlplan::runtime)
rtlplan_add_test(NAME runtime_integration_tests LABEL integration BOTH_BUILDS
  SOURCES test/closed_loop_test.cc test/recording_test.cc test/verdicts_test.cc
  DEPS rtlplan::runtime nlohmann_json::nlohmann_json)
rtlplan_add_test(NAME runtime_alloc_tests LABEL alloc BOTH_BUILDS
  SOURCES test/runner_alloc_test.cc
  DEPS rtlplan::runtime)
