rtlplan_add_module(NAME plot
  SOURCES src/figure.cc
  DEPS rtlplan::core)

rtlplan_add_test(NAME plot_unit_tests LABEL unit BOTH_BUILDS
  SOURCES test/figure_test.cc
  DEPS rtlplan::plot)
