rtlplan_add_module(NAME motion
  SOURCES src/motion_planner.cc
  DEPS rtlplan::ds rtlplan::qp rtlplan::core)

rtlplan_add_test(NAME motion_property_tests LABEL property BOTH_BUILDS
  SOURCES test/motion_planner_test.cc test/full_pose_test.cc
  DEPS rtlplan::motion)
rtlplan_add_test(NAME motion_alloc_tests LABEL alloc BOTH_BUILDS
  SOURCES test/motion_alloc_test.cc
  DEPS rtlplan::motion)
