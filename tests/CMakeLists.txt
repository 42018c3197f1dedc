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
    -P ${CMAKE_CURRENT_SOURCE_DIR}/packaging/run.cmake)
set_tests_properties(packaging.consumer_builds_against_install PROPERTIES LABELS integration
  TIMEOUT 300)

# Command-line transcripts, compared with golden files.
if(RTLPLAN_BUILD_APPS)
  file(GLOB cli_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cmd)
  foreach(case IN LISTS cli_cases)
    get_filename_component(name ${case} NAME_WE)
    add_test(NAME cli.${name}
      COMMAND ${CMAKE_COMMAND} -DRTLPLAN=$<TARGET_FILE:rtlplan> -DCASE=${case}
        -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_case.cmake)
    set_tests_properties(cli.${name} PROPERTIES LABELS golden)
  endforeach()
endif()

# The fuzz targets' entry points, replayed on their seed corpora in every build.
add_executable(ltl_parse_fuzz_replay ${PROJECT_SOURCE_DIR}/fuzz/ltl_parse_fuzzer.cc
  ${PROJECT_SOURCE_DIR}/fuzz/replay_main.cc)
target_link_libraries(ltl_parse_fuzz_replay PRIVATE rtlplan::logic)
rtlplan_set_warnings(ltl_parse_fuzz_replay)
add_test(NAME fuzz.ltl_parse_corpus_replay
  COMMAND ltl_parse_fuzz_replay ${PROJECT_SOURCE_DIR}/fuzz/corpus/ltl_parse
          ${PROJECT_SOURCE_DIR}/modules/logic/test/golden/malformed.ltl
          ${PROJECT_SOURCE_DIR}/examples/specs)
set_tests_properties(fuzz.ltl_parse_corpus_replay PROPERTIES LABELS property)
add_executable(hoa_read_fuzz_replay ${PROJECT_SOURCE_DIR}/fuzz/hoa_read_fuzzer.cc
  ${PROJECT_SOURCE_DIR}/fuzz/replay_main.cc)
target_link_libraries(hoa_read_fuzz_replay PRIVATE rtlplan::automata)
rtlplan_set_warnings(hoa_read_fuzz_replay)
add_test(NAME fuzz.hoa_read_corpus_replay
  COMMAND hoa_read_fuzz_replay ${PROJECT_SOURCE_DIR}/fuzz/corpus/hoa_read
          ${PROJECT_SOURCE_DIR}/tests/cli/data)
set_tests_properties(fuzz.hoa_read_corpus_replay PROPERTIES LABELS property)
