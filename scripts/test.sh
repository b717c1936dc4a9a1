#!/usr/bin/env bash
# Builds the release preset and runs every test (unit, CLI and scenario tests) with ctest.
# The last line printed is ctest's summary line.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release
jobs="$(nproc 2>/dev/null || echo 2)"
ctest --preset release -j "$jobs" --timeout 600
