rtlplan_add_module(NAME logic
  SOURCES src/formula.cc src/parser.cc src/printer.cc src/simplify.cc src/word.cc src/random.cc
  DEPS rtlplan::core)

rtlplan_add_test(NAME logic_unit_tests LABEL unit
  SOURCES test/formula_test.cc test/parser_test.cc test/printer_test.cc test/simplify_test.cc
          test/word_test.cc test/hostile_input_test.cc
  DEPS rtlplan::logic)
rtlplan_add_test(NAME logic_golden_tests LABEL golden
  SOURCES test/diagnostics_golden_test.cc
  DEPS rtlplan::logic)
rtlplan_add_test(NAME logic_property_tests LABEL property
  SOURCES test/logic_property_test.cc test/spot_lexer_test.cc
  DEPS rtlplan::logic)
