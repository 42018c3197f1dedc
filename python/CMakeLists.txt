# The Python package `rtlplan` over the C++ libraries (pybind11 and numpy from Debian).
# The extension module `_rtlplan` and the package's Python files are put together in
# <build>/python/rtlplan, so that PYTHONPATH=<build>/python finds `import rtlplan`;
# `cmake --install` puts the package into RTLPLAN_PYTHON_INSTALL_DIR.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, whose numpy and pytest we install
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "rtlplan: Python package skipped (needs python3-dev and pybind11-dev)")
  return()
endif()

pybind11_add_module(_rtlplan MODULE src/module.cc src/helpers.cc src/bindings.cc src/runs.cc
                    src/learning.cc)
target_compile_definitions(_rtlplan PRIVATE RTLPLAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(_rtlplan PRIVATE rtlplan::runtime rtlplan::learn rtlplan::sim rtlplan::ds
                                       rtlplan::task rtlplan::spec rtlplan::automata
                                       rtlplan::logic rtlplan::core)
target_compile_features(_rtlplan PRIVATE cxx_std_20)
# rtlplan.bridge and rtlplan.sim_robot, when Cyclone DDS is there (docs/bridge.md).
if(TARGET rtlplan::bridge)
  target_link_libraries(_rtlplan PRIVATE rtlplan::bridge)
  target_compile_definitions(_rtlplan PRIVATE RTLPLAN_HAVE_DDS=1)
endif()
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/rtlplan)
set_target_properties(_rtlplan PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
# The Python files, the type stubs of the extension module (checked by
# tests/test_typing.py) and py.typed, the marker that says the package is typed.
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rtlplan/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/rtlplan/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/rtlplan/py.typed)
foreach(f IN LISTS package_files)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${package_dir}/${name} COPYONLY)
endforeach()
# The interpreter the module is built for, which `import rtlplan` names when it does not
# load under another one.
configure_file(rtlplan/_build_info.py.in ${package_dir}/_build_info.py @ONLY)
list(APPEND package_files ${package_dir}/_build_info.py)

set(RTLPLAN_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "where `cmake --install` puts the Python package (relative to the prefix)")
set(RTLPLAN_PYTHON_INSTALL_DIR "${RTLPLAN_PYTHON_INSTALL_DIR}" PARENT_SCOPE)
set(Python3_EXECUTABLE "${Python3_EXECUTABLE}" PARENT_SCOPE)
install(TARGETS _rtlplan LIBRARY DESTINATION ${RTLPLAN_PYTHON_INSTALL_DIR}/rtlplan)
install(FILES ${package_files} DESTINATION ${RTLPLAN_PYTHON_INSTALL_DIR}/rtlplan)

# A sanitized build (the dev preset): the interpreter is not, so the AddressSanitizer
# runtime must be loaded before anything else, with libstdc++ (whose __cxa_throw it
# intercepts; python3 does not link it), and CPython's memory held at exit is not a leak
# of ours.
set(python_test_env "")
if("${CMAKE_CXX_FLAGS}" MATCHES "-fsanitize=[^ ]*address")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE _libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE _libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(python_test_env "LD_PRELOAD=${_libasan} ${_libstdcxx};ASAN_OPTIONS=detect_leaks=0")
endif()

if(RTLPLAN_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE have_pytest OUTPUT_QUIET ERROR_QUIET)
  if(have_pytest EQUAL 0)
    add_test(NAME python.pytest
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     --ignore=${CMAKE_CURRENT_SOURCE_DIR}/tests/test_sweeps.py
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    # Sweeps and falsification: Dask clusters of their own on loopback (docs/sweeps.md).
    add_test(NAME python.sweeps
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_sweeps.py)
    rtlplan_optimised_label(unit label)
    set(python_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};RTLPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};RTLPLAN_CLI=$<$<TARGET_EXISTS:rtlplan>:$<TARGET_FILE:rtlplan>>;PYTHONDONTWRITEBYTECODE=1;${python_test_env}")
    set_tests_properties(python.pytest PROPERTIES LABELS ${label} TIMEOUT 900
      ENVIRONMENT "${python_env}")
    set_tests_properties(python.sweeps PROPERTIES LABELS ${label} TIMEOUT 900
      ENVIRONMENT "${python_env}")
    # The timing script still runs (a smoke run: no timing is asserted).
    add_test(NAME python.benchmark_smoke
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/benchmarks/python/bench_python.py
                     --quick)
    set_tests_properties(python.benchmark_smoke PROPERTIES LABELS unit TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;${python_test_env}")
  else()
    message(STATUS "rtlplan: Python tests skipped (needs python3-pytest and python3-numpy)")
  endif()
endif()
