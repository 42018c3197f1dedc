# Installs the build tree into a scratch prefix, then configures, builds and
# runs a consumer project against it with find_package(rtlplan).
cmake_policy(VERSION 3.25)
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix"
  RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/build" -G "${GENERATOR}"
  -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
  "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/build" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed (${rc})")
endif()
execute_process(COMMAND "${WORK_DIR}/build/consumer" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "consumer printed: ${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "G\\(!h \\| s\\)")
  message(FATAL_ERROR "the consumer did not run as expected (${rc}): ${out}")
endif()

# The Python package, when it was built: importable from the installed tree alone.
# A sanitized build (the dev preset) needs the AddressSanitizer runtime loaded first.
if(PYTHON AND PYTHON_DIR)
  set(sanitizer_env "")
  if(CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
    execute_process(COMMAND ${CXX} -print-file-name=libasan.so OUTPUT_VARIABLE libasan
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CXX} -print-file-name=libstdc++.so OUTPUT_VARIABLE libstdcxx
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(sanitizer_env "LD_PRELOAD=${libasan} ${libstdcxx}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${WORK_DIR}/prefix/${PYTHON_DIR}"
    ${sanitizer_env} ${PYTHON} -c "import rtlplan, sys; a = rtlplan.translate('G(h -> F s)'); print(rtlplan.__file__); sys.exit(0 if a.accepts('h; cycle{s}') else 1)"
    WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "python imported: ${out}")
  if(NOT rc EQUAL 0 OR NOT out MATCHES "^${WORK_DIR}/prefix/")
    message(FATAL_ERROR "the installed Python package did not work (${rc}): ${out}${err}")
  endif()
endif()
