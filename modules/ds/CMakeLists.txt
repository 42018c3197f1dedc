rtlplan_add_module(NAME ds
  SOURCES src/nominal_motion.cc
  DEPS rtlplan::core)

rtlplan_add_test(NAME ds_unit_tests LABEL unit
  SOURCES test/nominal_motion_test.cc
  DEPS rtlplan::ds)
rtlplan_add_test(NAME ds_alloc_tests LABEL alloc
  SOURCES test/nominal_motion_alloc_test.cc
  DEPS rtlplan::ds)
