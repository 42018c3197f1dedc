find_package(nlohmann_json REQUIRED)

rtlplan_add_module(NAME ds
  SOURCES src/nominal_motion.cc src/npy.cc src/demonstration.cc src/mlp.cc src/motion_model.cc
  DEPS rtlplan::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

rtlplan_add_test(NAME ds_unit_tests LABEL unit BOTH_BUILDS
  SOURCES test/nominal_motion_test.cc test/npy_test.cc test/demonstration_test.cc
          test/mlp_test.cc test/motion_model_test.cc test/full_pose_test.cc
          test/hostile_input_test.cc
  DEPS rtlplan::ds)
rtlplan_add_test(NAME ds_alloc_tests LABEL alloc BOTH_BUILDS
  SOURCES test/nominal_motion_alloc_test.cc
  DEPS rtlplan::ds)
