rtlplan_add_module(NAME spec
  SOURCES src/spec.cc src/timeline.cc
  DEPS rtlplan::logic rtlplan::automata rtlplan::yaml rtlplan::core)

rtlplan_add_test(NAME spec_unit_tests LABEL unit
  SOURCES test/spec_test.cc
  DEPS rtlplan::spec)
