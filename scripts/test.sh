#!/usr/bin/env bash
# Builds the release preset and runs every test (unit, CLI and scenario tests) with ctest.
# The last line printed is ctest's summary line ("100% tests passed, 0 tests failed out of N").
set -uo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release || exit $?
jobs="$(nproc 2>/dev/null || echo 2)"
log="build/release/ctest.log"
ctest --preset release -j "$jobs" --timeout 600 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
# ctest prints its timing and the list of disabled tests after the summary line; repeat the
# summary so that it closes the output, as CI reads it.
summary="$(grep -E '^[0-9]+% tests passed' "$log" | tail -n 1)"
[ -n "$summary" ] && printf '\n%s\n' "$summary"
exit "$status"
