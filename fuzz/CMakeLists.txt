# Fuzz targets. Each target is one source defining LLVMFuzzerTestOneInput, built two ways:
# - with clang and TOTALSIM_FUZZ=ON (preset `fuzz`): a libFuzzer binary fuzz_<name>, and the
#   ctest tests fuzz.<name>.regressions (every kept crash input and seed, once) and
#   fuzz.<name>.short (TOTALSIM_FUZZ_SECONDS of fuzzing from the seed corpus, fixed seed);
# - in every other build (release, asan): a replay binary replay_<name> that runs the same
#   function over its seed corpus and fuzz/regressions/<name>/ (test fuzz_replay.<name>),
#   so that the crash inputs stay regression tests under GCC and its sanitizers too.
# The seed corpus of a target: fuzz/corpus/<name>/ when it exists, and the files named by
# SEEDS (files shipped elsewhere in the tree, e.g. the scenario files), copied at configure time
# into build/<preset>/fuzz/seeds/<name>/ (a copy is refreshed when its file changes), never
# kept twice in the sources.
# Crash inputs found by a fuzz run are written to build/<preset>/fuzz/artifacts/<name>/.
set(TOTALSIM_FUZZ_SECONDS 15 CACHE STRING "Length of each short fuzz run of the test suite (s)")

if(TOTALSIM_FUZZ)
  add_custom_target(fuzz_targets)
else()
  add_library(totalsim_fuzz_replay_main STATIC replay_main.cpp)
  target_link_libraries(totalsim_fuzz_replay_main PRIVATE totalsim_warnings)
endif()

function(totalsim_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;SEEDS" ${ARGN})
  set(_regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  file(MAKE_DIRECTORY ${_regressions})
  set(_corpus)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    list(APPEND _corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endif()
  if(ARG_SEEDS)
    set(_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds/${name})
    file(REMOVE_RECURSE ${_seeds})  # a seed whose file was deleted goes too
    foreach(_seed ${ARG_SEEDS})
      # Named by the path below the source tree (scenarios/tests/x.yaml: scenarios_tests_x.yaml).
      file(RELATIVE_PATH _relative ${PROJECT_SOURCE_DIR} ${_seed})
      string(REPLACE "/" "_" _flat ${_relative})
      configure_file(${_seed} ${_seeds}/${_flat} COPYONLY)
    endforeach()
    list(APPEND _corpus ${_seeds})
  endif()
  if(TOTALSIM_FUZZ)
    set(_exe fuzz_${name})
    add_executable(${_exe} ${ARG_SOURCES})
    target_link_libraries(${_exe} PRIVATE ${ARG_DEPS} totalsim_warnings)
    target_link_options(${_exe} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets ${_exe})
    set(_artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}/)
    set(_work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
    file(MAKE_DIRECTORY ${_artifacts} ${_work})
    set(_options -rss_limit_mb=2048 -timeout=20 -artifact_prefix=${_artifacts})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
      list(APPEND _options -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    endif()
    add_test(NAME fuzz.${name}.regressions
             COMMAND ${_exe} ${_options} -runs=0 ${_regressions} ${_corpus})
    # The work corpus lives in the build tree: a fuzz run never writes into the sources. It is
    # emptied first, and the corpus is never reloaded while fuzzing (-reload=0, else every 10 s
    # of wall time): with the fixed seed the inputs tried are then the same sequence on every
    # machine, a slow one trying a prefix of it, and a failure seen in CI is seen here too.
    # -verbosity=0: no line per new input, so that a crash report is what the log holds.
    list(JOIN _options " " _options_text)
    list(JOIN _corpus " " _corpus_text)
    add_test(NAME fuzz.${name}.short
             COMMAND sh -c "rm -rf '${_work}' && mkdir -p '${_work}' && exec \"$0\" ${_options_text} -seed=1 -reload=0 -verbosity=0 -max_total_time=${TOTALSIM_FUZZ_SECONDS} -print_final_stats=1 '${_work}' ${_corpus_text} '${_regressions}'"
                     $<TARGET_FILE:${_exe}>)
    set_tests_properties(fuzz.${name}.regressions fuzz.${name}.short PROPERTIES LABELS fuzz)
    # A fuzz run that ends past its time by more than a minute is stuck, not slow: an
    # out-of-memory report under ASan walks every live allocation while the input still runs,
    # which took CI's whole 900 s default. Failing at once keeps that log and CI's time.
    math(EXPR _short_timeout "${TOTALSIM_FUZZ_SECONDS} + 60")
    # COST: started among the first on a clean clone (no timing history), not at the end where
    # the two would keep one core each while the other tests are done.
    set_tests_properties(fuzz.${name}.short PROPERTIES TIMEOUT ${_short_timeout} COST 500)
  else()
    set(_exe replay_${name})
    add_executable(${_exe} ${ARG_SOURCES})
    target_link_libraries(${_exe} PRIVATE ${ARG_DEPS} totalsim_fuzz_replay_main totalsim_warnings)
    add_test(NAME ${TOTALSIM_TEST_PREFIX}fuzz_replay.${name} COMMAND ${_exe} ${_regressions} ${_corpus})
    set_tests_properties(${TOTALSIM_TEST_PREFIX}fuzz_replay.${name} PROPERTIES LABELS "unit;fuzz")
  endif()
endfunction()

# The row parser and solver behind `totalsim triangulate`.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/triangulate_rows_fuzz.cpp AND TARGET totalsim_triangulate_rows)
  totalsim_fuzz_target(triangulate_rows SOURCES triangulate_rows_fuzz.cpp
                       DEPS totalsim_triangulate_rows)
endif()
# The scenario loader: YAML text and --set overrides; seeded with every shipped scenario file.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scenario_loader_fuzz.cpp)
  file(GLOB _shipped_scenarios CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml
       ${PROJECT_SOURCE_DIR}/scenarios/tests/*.yaml)
  totalsim_fuzz_target(scenario_loader SOURCES scenario_loader_fuzz.cpp DEPS totalsim_scenarios
                       SEEDS ${_shipped_scenarios})
endif()
