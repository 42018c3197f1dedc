rtlplan_add_module(NAME core
  SOURCES src/budget.cc src/diagnostic.cc src/file.cc src/json_keys.cc src/stack.cc
          src/suggest.cc
  DEPS Eigen3::Eigen)

rtlplan_add_test(NAME core_unit_tests LABEL unit
  SOURCES test/diagnostic_test.cc test/fixed_vector_test.cc test/error_test.cc
          test/hostile_input_test.cc test/suggest_test.cc
  DEPS rtlplan::core)
rtlplan_add_test(NAME core_alloc_tests LABEL alloc BOTH_BUILDS
  SOURCES test/fixed_vector_alloc_test.cc test/alloc_counter_test.cc
  DEPS rtlplan::core)
