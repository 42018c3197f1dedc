rtlplan_add_module(NAME automata
  SOURCES src/bdd.cc src/automaton.cc src/postprocess.cc src/translate.cc src/hoa_write.cc
          src/hoa_read.cc src/product.cc src/wdba.cc src/never_claim.cc
  DEPS rtlplan::logic rtlplan::core)

rtlplan_add_test(NAME automata_unit_tests LABEL unit
  SOURCES test/bdd_test.cc test/translate_test.cc test/hoa_test.cc test/product_test.cc
          test/hostile_input_test.cc
  DEPS rtlplan::automata)
rtlplan_add_test(NAME automata_property_tests LABEL property
  SOURCES test/translate_property_test.cc test/spin_crosscheck_test.cc
  DEPS rtlplan::automata)
rtlplan_add_test(NAME automata_golden_tests LABEL golden
  SOURCES test/sizes_test.cc
  DEPS rtlplan::automata)
