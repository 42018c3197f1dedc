find_package(nlohmann_json REQUIRED)
# Learning nominal motions from demonstrations. The Neural-ODE trainer needs
# libtorch (Debian's libtorch-dev), an optional dependency: without it the module
# still builds, with the Fourier method, and TrainNode reports that it is missing.
find_package(Torch QUIET)
if(Torch_FOUND)
  set(RTLPLAN_WITH_TORCH ON CACHE INTERNAL "libtorch found for the NODE trainer")
else()
  set(RTLPLAN_WITH_TORCH OFF CACHE INTERNAL "libtorch found for the NODE trainer")
endif()

if(Torch_FOUND)
  set(node_source src/node_trainer_torch.cc)
else()
  set(node_source src/node_trainer_unavailable.cc)
endif()

rtlplan_add_module(NAME learn
  SOURCES src/synthetic.cc src/demo_recipe.cc src/evaluate.cc src/rollout_rmse.cc src/learn.cc
          ${node_source}
  DEPS rtlplan::core rtlplan::ds rtlplan::yaml rtlplan::plot
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

if(Torch_FOUND)
  message(STATUS "rtlplan: libtorch found, building the Neural-ODE trainer")
  target_link_libraries(rtlplan_learn PRIVATE torch ${CMAKE_DL_LIBS})
  # Torch's imported flags are fine, but its headers do not pass our warning set.
  set_source_files_properties(src/node_trainer_torch.cc PROPERTIES COMPILE_OPTIONS
    "-Wno-error;-Wno-shadow;-Wno-pedantic;-Wno-unused-parameter;-Wno-cast-qual;-Wno-extra")
else()
  message(STATUS "rtlplan: libtorch not found, the Neural-ODE trainer is not built")
endif()

rtlplan_add_test(NAME learn_unit_tests LABEL unit
  SOURCES test/synthetic_test.cc test/demo_recipe_test.cc test/fourier_test.cc
          test/full_pose_learn_test.cc test/recordings_test.cc
  DEPS rtlplan::learn nlohmann_json::nlohmann_json)
rtlplan_add_test(NAME learn_training_tests LABEL property
  SOURCES test/node_trainer_test.cc
  DEPS rtlplan::learn)
