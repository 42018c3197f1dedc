# Project-wide tests: every public header compiles on its own, the installed
# package works for a consumer, and the command line behaves as documented.

# Each public header, compiled alone in its own translation unit.
get_property(public_headers GLOBAL PROPERTY RTLPLAN_PUBLIC_HEADERS)
get_property(module_targets GLOBAL PROPERTY RTLPLAN_MODULE_TARGETS)
set(header_sources)
foreach(header IN LISTS public_headers)
  string(REGEX REPLACE ".*/include/" "" rel "${header}")
  string(MAKE_C_IDENTIFIER "${rel}" id)
  set(src "${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cc")
  file(CONFIGURE OUTPUT "${src}" CONTENT "#include \"${rel}\"\n#include \"${rel}\"\n")
  list(APPEND header_sources "${src}")
endforeach()
add_library(rtlplan_header_check OBJECT ${header_sources})
target_link_libraries(rtlplan_header_check PRIVATE ${module_targets})
rtlplan_set_warnings(rtlplan_header_check)

# The installed tree serves a consumer project (find_package(rtlplan)).
add_test(NAME packaging.consumer_builds_against_install
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/packaging
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/packaging_work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    "-DPYTHON=$<$<TARGET_EXISTS:_rtlplan>:${Python3_EXECUTABLE}>"
    "-DPYTHON_DIR=$<$<TARGET_EXISTS:_rtlplan>:${RTLPLAN_PYTHON_INSTALL_DIR}>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/packaging/run.cmake)
set_tests_properties(packaging.consumer_builds_against_install PROPERTIES LABELS integration
  TIMEOUT 300)

# The documentation's references resolve: no file cites a note that is not in the
# repository, and every relative link of README.md and docs/*.md finds its file and heading.
add_test(NAME docs.references_resolve
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.cmake)
set_tests_properties(docs.references_resolve PROPERTIES LABELS unit TIMEOUT 60)

# The code's structure follows docs/architecture.md's module map: no module includes one
# it does not link, nor an application; no include cycle between files. The check is run
# first on a made-up tree whose four faults it must find.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME structure.includes_follow_the_module_map
    COMMAND ${CMAKE_COMMAND} -E env
      sh -c "\"$1\" \"$2\" --self-test && \"$1\" \"$2\" \"$3\"" check
      ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_structure.py
      ${PROJECT_SOURCE_DIR})
  set_tests_properties(structure.includes_follow_the_module_map PROPERTIES LABELS unit
    TIMEOUT 60)
endif()

# Command-line transcripts, compared with golden files.
if(RTLPLAN_BUILD_APPS)
  file(GLOB cli_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cmd)
  foreach(case IN LISTS cli_cases)
    get_filename_component(name ${case} NAME_WE)
    add_test(NAME cli.${name}
      COMMAND ${CMAKE_COMMAND} -DRTLPLAN=$<TARGET_FILE:rtlplan> -DCASE=${case}
        -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_case.cmake)
    rtlplan_optimised_label(golden label)
    set_tests_properties(cli.${name} PROPERTIES LABELS ${label})
  endforeach()
endif()

# The fuzz targets' entry points, replayed on their corpora in every build: the seeds
# and a regression input for every crash, hang and silent acceptance found so far.
# name|libraries|extra inputs (besides fuzz/corpus/<name>)
set(fuzz_replays
    "ltl_parse|rtlplan::automata rtlplan::logic|modules/logic/test/golden/malformed.ltl examples/specs"
    "hoa_read|rtlplan::automata|tests/cli/data"
    "spec_load|rtlplan::task rtlplan::spec|examples/hot_pan/hot_pan.yaml examples/whiteboard/whiteboard.yaml examples/mannequin/mannequin.yaml examples/cooking/cooking.yaml"
    "timeline_load|rtlplan::spec|examples/hot_pan/events.yaml"
    "scenario_load|rtlplan::runtime|examples/whiteboard.yaml examples/mannequin.yaml examples/cooking.yaml"
    "scene_load|rtlplan::runtime rtlplan::sim|examples/whiteboard/scene.yaml examples/mannequin/scene.yaml examples/cooking/scene.yaml apps/dashboard/test/data/hostile_scene.yaml"
    "npy_read|rtlplan::ds|examples/models/hands.npy"
    "model_sidecar|rtlplan::ds|examples/models/hands.json examples/models/pan_stir.json"
    "demo_recipe|rtlplan::learn|examples/whiteboard/demos.yaml examples/mannequin/demos.yaml examples/cooking/demos.yaml"
    "dashboard_command|rtlplan_dashboard rtlplan::runtime nlohmann_json::nlohmann_json|"
    "recording_read|rtlplan::runtime nlohmann_json::nlohmann_json|")
find_package(nlohmann_json REQUIRED)
foreach(entry ${fuzz_replays})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 deps)
  list(GET parts 2 extra)
  separate_arguments(deps)
  separate_arguments(extra)
  set(inputs ${PROJECT_SOURCE_DIR}/fuzz/corpus/${name})
  foreach(e ${extra})
    list(APPEND inputs ${PROJECT_SOURCE_DIR}/${e})
  endforeach()
  add_executable(${name}_fuzz_replay ${PROJECT_SOURCE_DIR}/fuzz/${name}_fuzzer.cc
                 ${PROJECT_SOURCE_DIR}/fuzz/replay_main.cc)
  target_include_directories(${name}_fuzz_replay PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
  target_link_libraries(${name}_fuzz_replay PRIVATE ${deps})
  target_compile_definitions(${name}_fuzz_replay PRIVATE RTLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  rtlplan_set_warnings(${name}_fuzz_replay)
  add_test(NAME fuzz.${name}_corpus_replay COMMAND ${name}_fuzz_replay ${inputs})
  set_tests_properties(fuzz.${name}_corpus_replay PROPERTIES LABELS property)
endforeach()

# One build, one behaviour: the scenarios under examples/ and seeded random schedules of
# every task (tests/builds/), run by this build and by the build in RTLPLAN_COMPARE_BUILD
# (the release preset names the dev build) with the same seeds, reach the same verdicts,
# hold every one, and log the same trajectories (tolerance: tests/builds/compare_builds.py).
# Skipped when that build is missing, unless RTLPLAN_REQUIRE_COMPARE is set (make test).
set(RTLPLAN_COMPARE_BUILD "" CACHE PATH "another build tree of rtlplan to compare runs with")
if(RTLPLAN_BUILD_APPS AND RTLPLAN_COMPARE_BUILD)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(compare_mujoco "")
  if(RTLPLAN_WITH_MUJOCO)
    set(compare_mujoco --mujoco)
  endif()
  add_test(NAME builds.examples_agree_with_the_other_build
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/builds/compare_builds.py
      --reference ${RTLPLAN_COMPARE_BUILD}/apps/cli/rtlplan --candidate $<TARGET_FILE:rtlplan>
      --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/compare_builds
      --seeds 3 ${compare_mujoco})
  rtlplan_optimised_label(integration label)
  set_tests_properties(builds.examples_agree_with_the_other_build PROPERTIES
    LABELS ${label} SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
