# Tests that run the totalsim binary itself on files (TOTALSIM_CLI_PATH).
# suite_cli_test.cpp runs in the release tree only: 70 s under the sanitizers for runs that
# tests/studies/suite_*_test.cpp (library, with a stand-in for `totalsim run`) cover there.
# So do the three that redraw pictures from run files (render, redraw, video: 39 s there):
# under ASan most of their time is Mesa's shader compiler allocating through ASan's allocator
# (a `totalsim render` 0.78 s against 0.25 s), the drawing code is under the sanitizers in
# tests/render and tests/pictures, and every `run` of run_cli_test draws its snapshots there.
totalsim_tests_in_directory(DEPS totalsim_localization totalsim_run nlohmann_json::nlohmann_json
                            LABELS cli RELEASE_ONLY suite_cli_test.cpp render_cli_test.cpp
                            redraw_test.cpp video_test.cpp)
add_dependencies(apps_tests totalsim)
# The per-row work of `totalsim triangulate`, tested as a library (the fuzz target's too).
target_link_libraries(apps_tests PRIVATE totalsim_triangulate_rows)

# The files of `totalsim suite` read by real consumers, from one suite run (the fixture, which
# kills one run's child with SIGKILL): junit.xml against docs/ant-junit.xsd with xmllint, read by
# python3-junitparser, report.html in headless Chromium. Release tree only (they run the CLI as
# a user would). A missing tool is a skip with the reason (exit 77); under CI=true a failure.
if(NOT TOTALSIM_SANITIZE)
  # Found here, not only in python/: a fresh configure reaches this directory first.
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(_suite_script ${CMAKE_CURRENT_SOURCE_DIR}/suite_consumers.py)
  set(_suite_out ${CMAKE_CURRENT_BINARY_DIR}/suite_consumers)
  add_test(NAME apps.suite_consumers.make
           COMMAND ${Python3_EXECUTABLE} ${_suite_script} make $<TARGET_FILE:totalsim>
                   ${PROJECT_SOURCE_DIR} ${_suite_out})
  set_tests_properties(apps.suite_consumers.make PROPERTIES FIXTURES_SETUP suite_consumers
                       LABELS cli TIMEOUT 120)
  add_test(NAME apps.suite_consumers.xmllint
           COMMAND ${Python3_EXECUTABLE} ${_suite_script} xmllint ${PROJECT_SOURCE_DIR} ${_suite_out})
  add_test(NAME apps.suite_consumers.junitparser
           COMMAND ${Python3_EXECUTABLE} ${_suite_script} junitparser ${_suite_out})
  add_test(NAME apps.suite_consumers.chromium
           COMMAND ${Python3_EXECUTABLE} ${_suite_script} chromium ${_suite_out})
  set_tests_properties(apps.suite_consumers.xmllint apps.suite_consumers.junitparser
                       apps.suite_consumers.chromium PROPERTIES FIXTURES_REQUIRED suite_consumers
                       LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
