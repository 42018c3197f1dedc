rtlplan_add_module(NAME task
  SOURCES src/planner.cc src/analysis.cc src/replay.cc
  DEPS rtlplan::spec rtlplan::automata rtlplan::core)

rtlplan_add_test(NAME task_unit_tests LABEL unit BOTH_BUILDS
  SOURCES test/planner_test.cc test/analysis_test.cc
  DEPS rtlplan::task)
rtlplan_add_test(NAME task_property_tests LABEL property BOTH_BUILDS
  SOURCES test/planner_property_test.cc test/analysis_property_test.cc
  DEPS rtlplan::task)
rtlplan_add_test(NAME task_alloc_tests LABEL alloc BOTH_BUILDS
  SOURCES test/planner_alloc_test.cc
  DEPS rtlplan::task)
