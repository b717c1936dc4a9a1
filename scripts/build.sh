#!/usr/bin/env bash
# Configures and builds one CMake preset (default: release) after installing what is missing.
# Usage: scripts/build.sh [release|debug|asan|fuzz]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
scripts/setup.sh
jobs="${TOTALSIM_BUILD_JOBS:-$(nproc 2>/dev/null || echo 2)}"  # TOTALSIM_BUILD_JOBS: parallel compiles
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$jobs"
