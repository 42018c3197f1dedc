# MuJoCo 2.2.2 (Debian's libmujoco-dev) is optional: without it the kinematic plant
# is the only one and MujocoSim says how to get the other.
find_package(mujoco 2.2 QUIET)
if(mujoco_FOUND)
  # Debian 12's mujocoConfig lists qhull's include folder, which libmujoco-dev does
  # not depend on: drop it.
  get_target_property(_mj_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  list(FILTER _mj_inc EXCLUDE REGEX "libqhull_r")
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mj_inc}")
  set(mujoco_source src/mujoco_sim.cc)
  set(RTLPLAN_WITH_MUJOCO ON CACHE INTERNAL "MuJoCo backend built")
  message(STATUS "rtlplan: MuJoCo ${mujoco_VERSION} found, building the MuJoCo plant")
else()
  set(mujoco_source src/mujoco_unavailable.cc)
  set(RTLPLAN_WITH_MUJOCO OFF CACHE INTERNAL "MuJoCo backend built")
  message(STATUS "rtlplan: MuJoCo not found, the MuJoCo plant is not built")
endif()

rtlplan_add_module(NAME sim
  SOURCES src/kinematic_sim.cc src/world.cc src/mjcf.cc ${mujoco_source}
  DEPS rtlplan::core rtlplan::control)
if(mujoco_FOUND)
  target_link_libraries(rtlplan_sim PRIVATE mujoco::mujoco)
endif()

rtlplan_add_test(NAME sim_unit_tests LABEL unit BOTH_BUILDS
  SOURCES test/kinematic_sim_test.cc test/world_test.cc test/mujoco_sim_test.cc
  DEPS rtlplan::sim)
rtlplan_add_test(NAME sim_alloc_tests LABEL alloc BOTH_BUILDS
  SOURCES test/sim_alloc_test.cc
  DEPS rtlplan::sim)
