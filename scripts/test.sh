#!/usr/bin/env bash
# Builds and runs every test, in one ctest run over three build trees:
#   release  unit, CLI and scenario tests (-O3, the build users run);
#   asan     the same tests, the libraries and the CLI under AddressSanitizer +
#            UndefinedBehaviorSanitizer, the test code under AddressSanitizer (names asan.*),
#            plus the release-vs-asan trajectory comparison (asan.builds.identical_trajectories);
#   fuzz     libFuzzer targets (clang-14): kept crash inputs, then a short fuzz run each (fuzz.*);
#            built beside the asan tree.
# TOTALSIM_TEST_BUILDS="release" (or any subset) narrows it for a quick local run.
# The last line printed is ctest's summary line ("100% tests passed, 0 tests failed out of N").
set -uo pipefail
cd "$(dirname "$0")/.."
builds="${TOTALSIM_TEST_BUILDS:-release asan fuzz}"
for preset in $builds; do
  case "$preset" in
    release | asan | fuzz) ;;
    *) echo "test.sh: TOTALSIM_TEST_BUILDS: unknown build '$preset' (allowed: release asan fuzz)" >&2
       exit 2 ;;
  esac
done
# The fuzz tree (clang, small) builds beside the sanitizer tree, one file at a time, its output
# in a log printed when it is done: it fills the cores where the other build waits on one long
# file, a link or a configure step (on a clean clone the fuzz tree took 46 s alone). It starts
# after the first build, which installs what is missing: two package installs never run at once.
with_fuzz=false
case " $builds " in *" fuzz "*) with_fuzz=true ;; esac
fuzz_pid=""
fuzz_log="build/fuzz-build.log"
start_fuzz_build() {
  mkdir -p build
  echo "== building fuzz beside it ($(date -u +%H:%M:%S)); its output: $fuzz_log"
  TOTALSIM_BUILD_JOBS=1 scripts/build.sh fuzz > "$fuzz_log" 2>&1 &
  fuzz_pid=$!
}
for preset in $builds; do
  [ "$preset" = fuzz ] && continue
  echo "== building $preset ($(date -u +%H:%M:%S))"
  scripts/build.sh "$preset"
  status=$?
  if [ "$status" -ne 0 ]; then
    [ -n "$fuzz_pid" ] && kill "$fuzz_pid" 2>/dev/null
    exit "$status"
  fi
  if $with_fuzz && [ -z "$fuzz_pid" ]; then start_fuzz_build; fi
done
if $with_fuzz; then
  [ -n "$fuzz_pid" ] || start_fuzz_build  # the fuzz tree alone
  wait "$fuzz_pid"
  fuzz_status=$?
  echo "== fuzz build done ($(date -u +%H:%M:%S)), exit $fuzz_status"
  tail -n 5 "$fuzz_log"
  if [ "$fuzz_status" -ne 0 ]; then
    cat "$fuzz_log"
    exit "$fuzz_status"
  fi
fi
echo "== testing ($(date -u +%H:%M:%S))"

# One ctest run over all the trees: one schedule for both cores, one summary line.
mkdir -p build/all
{
  echo "# Written by scripts/test.sh: the build trees it tests in one ctest run."
  for preset in $builds; do echo "subdirs(\"$PWD/build/$preset\")"; done
} > build/all/CTestTestfile.cmake

# One test more than the cores: a test waiting on a child, a signal or Slurm's scheduler leaves
# its core to the next one (11 s less on the 2-core machine; -j 2 left 24 CPU-seconds idle).
jobs="$(( $(nproc 2>/dev/null || echo 2) + 1 ))"
log="build/all/ctest.log"
ctest --test-dir build/all -j "$jobs" --timeout 900 --output-on-failure 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
# ctest prints its timing and the list of disabled tests after the summary line; repeat the
# summary so that it closes the output, as CI reads it.
summary="$(grep -E '^[0-9]+% tests passed' "$log" | tail -n 1)"
[ -n "$summary" ] && printf '\n%s\n' "$summary"
exit "$status"
