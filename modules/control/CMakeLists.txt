rtlplan_add_module(NAME control
  SOURCES src/panda.cc src/controller.cc
  DEPS rtlplan::core)

rtlplan_add_test(NAME control_unit_tests LABEL unit BOTH_BUILDS
  SOURCES test/panda_test.cc test/controller_test.cc
  DEPS rtlplan::control)
