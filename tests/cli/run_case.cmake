# Runs one CLI case: CASE is a .cmd file whose first line holds the arguments
# (after `rtlplan`); stdout, stderr and the exit code are compared with the
# .expected file beside it. RTLPLAN_UPDATE_GOLDEN=1 rewrites it instead.
cmake_policy(VERSION 3.25)
# A first line "sh: COMMANDS" runs COMMANDS with /bin/sh instead, `$RTLPLAN` naming the
# program: for what arguments cannot say (a full disk, a closed stream, a small stack, a
# FIFO, an input made on the fly).
# (Read as one string: file(STRINGS) would cut a line at each ';' of a shell command.)
file(READ "${CASE}" content)
string(FIND "${content}" "\n" eol)
string(SUBSTRING "${content}" 0 ${eol} args_line)
if(args_line MATCHES "^sh: (.*)$")
  set(script "${CMAKE_MATCH_1}")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "RTLPLAN=${RTLPLAN}" /bin/sh -c "${script}"
    WORKING_DIRECTORY "${SOURCE_DIR}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(actual "$ ${script}\n${out}")
else()
  separate_arguments(args UNIX_COMMAND "${args_line}")
  execute_process(COMMAND "${RTLPLAN}" ${args}
    WORKING_DIRECTORY "${SOURCE_DIR}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(actual "$ rtlplan ${args_line}\n${out}")
endif()
if(NOT err STREQUAL "")
  string(APPEND actual "[stderr]\n${err}")
endif()
string(APPEND actual "[exit ${rc}]\n")
string(REGEX REPLACE "\\.cmd$" ".expected" expected_file "${CASE}")
if("$ENV{RTLPLAN_UPDATE_GOLDEN}" STREQUAL "1")
  file(WRITE "${expected_file}" "${actual}")
  return()
endif()
if(NOT EXISTS "${expected_file}")
  message(FATAL_ERROR "missing ${expected_file}; create it with RTLPLAN_UPDATE_GOLDEN=1\n${actual}")
endif()
file(READ "${expected_file}" expected)
if(NOT expected STREQUAL actual)
  message(FATAL_ERROR "CLI output differs from ${expected_file}\n--- expected\n${expected}--- actual\n${actual}")
endif()
