# The live dashboard: an HTTP server (cpp-httplib) for the page built with npm from
# its lockfile. Only this target includes the HTTP library (docs/architecture.md §1).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json REQUIRED)
find_program(NPM_EXECUTABLE npm REQUIRED)

set(web_src ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(web_out ${CMAKE_CURRENT_BINARY_DIR}/web)
# The packages, from the lockfile (again only when it changes), then the page's modules
# bundled by esbuild into app.js and app.css (three.js, uPlot and elkjs inside).
set(npm_stamp ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp)
add_custom_command(
  OUTPUT ${npm_stamp}
  COMMAND ${NPM_EXECUTABLE} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${npm_stamp}
  WORKING_DIRECTORY ${web_src}
  DEPENDS ${web_src}/package.json ${web_src}/package-lock.json
  COMMENT "Installing the dashboard's packages (npm ci)")
file(GLOB web_modules CONFIGURE_DEPENDS ${web_src}/src/*.js)
set(web_outputs ${web_out}/app.js ${web_out}/app.css ${web_out}/index.html ${web_out}/style.css
                ${web_out}/elk-worker.min.js)
add_custom_command(
  OUTPUT ${web_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${web_out}
  COMMAND ${web_src}/node_modules/.bin/esbuild src/main.js --bundle --format=esm --minify
          --target=es2022 --legal-comments=eof --log-level=warning --outfile=${web_out}/app.js
  COMMAND ${CMAKE_COMMAND} -E copy index.html style.css node_modules/elkjs/lib/elk-worker.min.js
          ${web_out}/
  WORKING_DIRECTORY ${web_src}
  DEPENDS ${npm_stamp} ${web_modules} ${web_src}/index.html ${web_src}/style.css
  COMMENT "Bundling the dashboard's page (esbuild)")
add_custom_target(dashboard_web ALL DEPENDS ${web_outputs})

add_library(rtlplan_dashboard STATIC src/dashboard.cc src/http_server.cc)
target_include_directories(rtlplan_dashboard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(rtlplan_dashboard PRIVATE RTLPLAN_DASHBOARD_WEB_DIR="${web_out}")
target_link_libraries(rtlplan_dashboard PUBLIC rtlplan::runtime
                      PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
add_dependencies(rtlplan_dashboard dashboard_web)
rtlplan_set_warnings(rtlplan_dashboard)

if(RTLPLAN_BUILD_TESTS)
  add_executable(dashboard_tests test/dashboard_test.cc test/hostile_client_test.cc)
  target_link_libraries(dashboard_tests PRIVATE rtlplan_dashboard PkgConfig::HTTPLIB rtlplan::testing
                        GTest::gtest GTest::gtest_main)
  rtlplan_set_warnings(dashboard_tests)
  gtest_discover_tests(dashboard_tests PROPERTIES LABELS integration
                       ENVIRONMENT "RTLPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}" DISCOVERY_MODE PRE_TEST)
  find_program(NODE_EXECUTABLE node)
  # The page's code: eslint, and unit tests of its pure functions (Node's test runner).
  if(NODE_EXECUTABLE)
    add_test(NAME dashboard.web_lint COMMAND ${web_src}/node_modules/.bin/eslint --max-warnings=0 .
             WORKING_DIRECTORY ${web_src})
    add_test(NAME dashboard.web_unit COMMAND ${NODE_EXECUTABLE} --test test/
             WORKING_DIRECTORY ${web_src})
    set_tests_properties(dashboard.web_lint dashboard.web_unit PROPERTIES LABELS unit TIMEOUT 120)
  endif()
  # End to end in headless Chromium (Debian's chromium, driven by playwright-core).
  find_program(CHROMIUM_EXECUTABLE chromium)
  if(CHROMIUM_EXECUTABLE AND NODE_EXECUTABLE)
    add_test(NAME dashboard.e2e_in_chromium
             COMMAND ${NODE_EXECUTABLE} ${web_src}/e2e.test.mjs $<TARGET_FILE:rtlplan>
                     ${PROJECT_SOURCE_DIR}/examples ${CHROMIUM_EXECUTABLE}
                     ${CMAKE_CURRENT_BINARY_DIR}/e2e
                     ${CMAKE_CURRENT_SOURCE_DIR}/test/data/hostile_names.yaml
             WORKING_DIRECTORY ${web_src})
    # Paced in real time: run alone, so that other tests do not load the machine meanwhile.
    set_tests_properties(dashboard.e2e_in_chromium PROPERTIES LABELS integration TIMEOUT 600
                         RUN_SERIAL TRUE)
  else()
    message(STATUS "rtlplan: chromium or node missing, the dashboard's end-to-end test is not registered")
  endif()
  # `rtlplan serve` refuses options that would freeze the loop or mislead (a speed of 0,
  # a port out of range).
  # Each case: name|argument|the message expected (a regular expression).
  set(serve_rejects
      "speed_zero|--speed=0|speed must lie in \\[0.05, 20\\], got 0"
      "speed_negative|--speed=-1|speed must lie in \\[0.05, 20\\], got -1"
      "speed_nan|--speed=nan|speed must lie in \\[0.05, 20\\], got nan"
      "port_too_large|--port=99999|port must lie in \\[0, 65535\\], got 99999"
      "bad_allowed_host|--allow-host=a b|allowed host must be")
  foreach(case IN LISTS serve_rejects)
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 arg)
    list(GET parts 2 expect)
    add_test(NAME dashboard.serve_rejects_${name}
             COMMAND ${CMAKE_COMMAND} -DRTLPLAN=$<TARGET_FILE:rtlplan>
                     -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/whiteboard.yaml "-DARGS=${arg}"
                     "-DEXPECT=${expect}" -P ${CMAKE_CURRENT_SOURCE_DIR}/test/serve_rejects.cmake)
    set_tests_properties(dashboard.serve_rejects_${name} PROPERTIES LABELS unit TIMEOUT 60)
  endforeach()
endif()
