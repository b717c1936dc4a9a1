# Test code itself is not optimized much: its compile time is mostly code generation for the
# GoogleTest macros (a precompiled header saved nothing measurable), and only the libraries'
# optimization level matters for speed and for the results (see README, determinism).
# -O0 compiles a test file in about 60 % of the time of -O1 under the sanitizers, 80 % without.
function(_totalsim_test_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} totalsim_test_support GTest::gtest_main GTest::gmock
                                        totalsim_warnings)
  target_compile_options(${name} PRIVATE -O0)
  # Under the sanitizers the test code has AddressSanitizer but not UBSan's checks (the
  # libraries and the CLI, the code that ships, keep both): UBSan's instrumentation was a third
  # of a test batch's compile time (31 s against 21 s for tests/studies).
  if(TOTALSIM_SANITIZE)
    target_compile_options(${name} PRIVATE -fno-sanitize=undefined)
  endif()
endfunction()

# totalsim_test(name SOURCES ... DEPS ... [LABELS ...]): one GoogleTest binary, discovered by ctest.
function(totalsim_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  _totalsim_test_target(${name} SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  gtest_discover_tests(${name} NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60 TEST_PREFIX "${TOTALSIM_TEST_PREFIX}${name}."
                       PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# The test suites (first argument of TEST, TEST_F, TEST_P, TYPED_TEST) that source defines, as a
# GoogleTest filter: "Suite.*:*/Suite.*" for each (the second form names parameterized tests);
# ${out_var}_suites the suites, ${out_var}_count the number of those lines (its tests' count).
function(_totalsim_suite_filter source out_var)
  file(STRINGS ${source} _lines REGEX "^(TEST|TEST_F|TEST_P|TYPED_TEST|TYPED_TEST_P)\\(")
  list(LENGTH _lines _count)
  set(${out_var}_count ${_count} PARENT_SCOPE)
  set(_suites "")
  foreach(line ${_lines})
    string(REGEX REPLACE "^[A-Z_]+\\( *([A-Za-z0-9_]+) *,.*" "\\1" _suite "${line}")
    list(APPEND _suites ${_suite})
  endforeach()
  list(REMOVE_DUPLICATES _suites)
  if(NOT _suites)
    message(FATAL_ERROR "${source}: defines no TEST, TEST_F or TEST_P at the start of a line")
  endif()
  set(_filter "")
  foreach(suite ${_suites})
    list(APPEND _filter "${suite}.*" "*/${suite}.*")
  endforeach()
  list(JOIN _filter ":" _filter)
  set(${out_var} "${_filter}" PARENT_SCOPE)
  set(${out_var}_suites "${_suites}" PARENT_SCOPE)
endfunction()

# totalsim_tests_in_directory(DEPS ... [LABELS ...]): every *_test.cpp of the calling folder,
# compiled into ONE test binary <folder>_tests, in unity batches (the GoogleTest, Eigen and
# project headers are parsed once per batch, not once per file: about a third of the test build).
# ctest still names each test after its file, <folder>_<file>.<Suite>.<Test>
# (tests/localization/total_test.cpp -> localization_total_test.TotalTest.*): each file's tests
# are discovered with a filter on the suites it defines, and no two files may define the same
# suite. Under the sanitizers the filter makes one ctest test of each file
# (asan.localization_total_test). File-local helpers must sit in an anonymous namespace with
# names unique in the folder.
set(TOTALSIM_TEST_UNITY_BATCH 16 CACHE STRING
    "test files compiled together in one unity batch (1: none)")
# RELEASE_ONLY names files of the folder left out of the sanitizer tree (slow end-to-end tests
# of the CLI whose code the other tests cover under the sanitizers).
function(totalsim_tests_in_directory)
  cmake_parse_arguments(ARG "" "" "DEPS;LABELS;RELEASE_ONLY" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  if(TOTALSIM_SANITIZE)
    foreach(file ${ARG_RELEASE_ONLY})
      list(REMOVE_ITEM _sources ${CMAKE_CURRENT_SOURCE_DIR}/${file})
    endforeach()
  endif()
  get_filename_component(_folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  set(_target ${_folder}_tests)
  _totalsim_test_target(${_target} SOURCES ${_sources} DEPS ${ARG_DEPS})
  set_target_properties(${_target} PROPERTIES UNITY_BUILD ${TOTALSIM_UNITY_BUILD}
                        UNITY_BUILD_BATCH_SIZE ${TOTALSIM_TEST_UNITY_BATCH})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  set(_seen "")
  foreach(source ${_sources})
    get_filename_component(_stem ${source} NAME_WE)
    _totalsim_suite_filter(${source} _filter)
    foreach(suite ${_filter_suites})
      if(suite IN_LIST _seen)
        message(FATAL_ERROR "${source}: test suite ${suite} is also defined by another file of "
                            "${CMAKE_CURRENT_SOURCE_DIR}: give each file its own suites")
      endif()
    endforeach()
    list(APPEND _seen ${_filter_suites})
    if(TOTALSIM_SANITIZE)
      # Under the sanitizers a file's tests run in one process, one ctest test per file
      # (asan.<folder>_<file>): each process costs 58 ms there (ASan's start, LeakSanitizer's
      # scan at exit) against 7 ms in release, 50 CPU-seconds over the ~880 tests. The release
      # tree keeps one process and one ctest name per test.
      # COST, for the order of a clean clone's run (no timing history): the longest first, so
      # that the many short tests fill the cores at the end. The number of tests of the file
      # stands for its length, ten times for the CLI's (each starts the program).
      set(_cost ${_filter_count})
      if("cli" IN_LIST ARG_LABELS)
        math(EXPR _cost "${_cost} * 10")
      endif()
      add_test(NAME ${TOTALSIM_TEST_PREFIX}${_folder}_${_stem}
               COMMAND ${_target} --gtest_filter=${_filter})
      set_tests_properties(${TOTALSIM_TEST_PREFIX}${_folder}_${_stem} PROPERTIES
                           LABELS "${ARG_LABELS}" COST ${_cost})
    else()
      gtest_discover_tests(${_target} NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60
                           TEST_PREFIX "${TOTALSIM_TEST_PREFIX}${_folder}_${_stem}."
                           TEST_FILTER "${_filter}"
                           PROPERTIES LABELS "${ARG_LABELS}")
    endif()
  endforeach()
endfunction()

add_library(totalsim_test_support INTERFACE)
target_include_directories(totalsim_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_compile_definitions(totalsim_test_support INTERFACE
  TOTALSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TOTALSIM_CLI_PATH="$<TARGET_FILE:totalsim>")

foreach(component core localization sim robot sensor scenarios run studies render pictures apps)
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
                       TIMEOUT 240 RUN_SERIAL FALSE
                       # The longest single test (50 to 90 s): started first on a clean clone
                       # (no timing history), so that it runs beside the others, not after them.
                       COST 1000)
endif()

# Every C and C++ file of the repository as .clang-format says (release tree only: once per run).
if(NOT TOTALSIM_SANITIZE)
  add_test(NAME format.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
  set_tests_properties(format.clang_format PROPERTIES LABELS "format")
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
