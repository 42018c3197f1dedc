rtlplan_add_module(NAME sim
  SOURCES src/kinematic_sim.cc src/world.cc
  DEPS rtlplan::core rtlplan::control)

rtlplan_add_test(NAME sim_unit_tests LABEL unit
  SOURCES test/kinematic_sim_test.cc test/world_test.cc
  DEPS rtlplan::sim)
rtlplan_add_test(NAME sim_alloc_tests LABEL alloc
  SOURCES test/sim_alloc_test.cc
  DEPS rtlplan::sim)
