# totalsim_test(name SOURCES ... DEPS ... [LABELS ...]): one GoogleTest binary, discovered by ctest.
# Tests mirror the source tree: tests/<component>/<file>_test.cpp tests <component>/<file>.*.
function(totalsim_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} totalsim_test_support GTest::gtest_main GTest::gmock
                                        totalsim_warnings)
  # Test code itself is not optimized much: its compile time is mostly code generation for the
  # GoogleTest macros (a precompiled header saved nothing measurable), and only the libraries'
  # optimization level matters for speed and for the results (see README, determinism).
  # -O0 compiles a test file in about 60 % of the time of -O1 under the sanitizers, 80 % without.
  target_compile_options(${name} PRIVATE -O0)
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  gtest_discover_tests(${name} NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60 TEST_PREFIX "${TOTALSIM_TEST_PREFIX}${name}."
                       PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# totalsim_tests_in_directory(DEPS ... [LABELS ...]): every *_test.cpp of the calling folder
# becomes its own test binary, named <folder>_<file> (tests/localization/total_test.cpp ->
# localization_total_test).
function(totalsim_tests_in_directory)
  cmake_parse_arguments(ARG "" "" "DEPS;LABELS" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  get_filename_component(_folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  foreach(source ${_sources})
    get_filename_component(_stem ${source} NAME_WE)
    totalsim_test(${_folder}_${_stem} SOURCES ${source} DEPS ${ARG_DEPS} LABELS ${ARG_LABELS})
  endforeach()
endfunction()

add_library(totalsim_test_support INTERFACE)
target_include_directories(totalsim_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_compile_definitions(totalsim_test_support INTERFACE
  TOTALSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TOTALSIM_CLI_PATH="$<TARGET_FILE:totalsim>")

foreach(component core localization sim robot sensor scenarios render apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

# The README's Slurm recipe on a one-node Slurm started by the test (release tree only: it runs
# the CLI as a user would). Skips with the reason where Slurm cannot start; under CI it must run.
if(NOT TOTALSIM_SANITIZE)
  add_test(NAME slurm.sweep_recipe
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_sweep_test.sh $<TARGET_FILE:totalsim>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm.sweep_recipe PROPERTIES LABELS "slurm;cli" SKIP_RETURN_CODE 77
                       TIMEOUT 240 RUN_SERIAL FALSE)
endif()

# Determinism across builds: the same scenario and seed through another build's totalsim (the
# asan preset points at the release build) must give byte-identical trajectories.
set(TOTALSIM_REFERENCE_CLI "" CACHE FILEPATH
    "totalsim binary of another build to compare trajectories with (test builds.identical_trajectories)")
if(TOTALSIM_REFERENCE_CLI)
  add_test(NAME ${TOTALSIM_TEST_PREFIX}builds.identical_trajectories
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/builds/compare_runs.sh ${TOTALSIM_REFERENCE_CLI}
                   $<TARGET_FILE:totalsim> ${PROJECT_SOURCE_DIR}/scenarios/square_loop.yaml 60)
  set_tests_properties(${TOTALSIM_TEST_PREFIX}builds.identical_trajectories PROPERTIES
                       LABELS "scenario;determinism" SKIP_RETURN_CODE 77)
endif()
