# `rtlplan serve` refuses an option that would freeze the loop or mislead:
# it must exit non-zero, at once, with a message matching EXPECT.
#   cmake -DRTLPLAN=... -DSCENARIO=... "-DARGS=--speed=0" "-DEXPECT=regex" -P serve_rejects.cmake
execute_process(COMMAND ${RTLPLAN} serve ${SCENARIO} ${ARGS}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 20)
if(rc EQUAL 0 OR NOT rc MATCHES "^[0-9]+$")
  message(FATAL_ERROR "rtlplan serve ${ARGS}: expected a refusal, got '${rc}'\n${out}${err}")
endif()
if(NOT err MATCHES "${EXPECT}")
  message(FATAL_ERROR "rtlplan serve ${ARGS}: expected a message matching '${EXPECT}', got:\n${err}")
endif()
message(STATUS "rtlplan serve ${ARGS}: exit ${rc}: ${err}")
