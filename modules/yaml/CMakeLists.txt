find_package(yaml-cpp REQUIRED)

# The YAML reader every file format uses (specs, timelines, scenarios, scenes, demo
# recipes): below spec, so that a module that reads YAML need not link the LTL stack.
rtlplan_add_module(NAME yaml
  SOURCES src/yaml.cc
  DEPS rtlplan::core yaml-cpp)

rtlplan_add_test(NAME yaml_unit_tests LABEL unit BOTH_BUILDS
  SOURCES test/yaml_test.cc
  DEPS rtlplan::yaml)
