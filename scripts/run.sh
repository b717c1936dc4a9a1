#!/usr/bin/env bash
# The main job: builds the release preset and runs the default scenario headless.
# Results go to runs/square_loop/ (trajectory.csv, *.tum, summary.json, snapshots).
# Extra arguments go to `totalsim run` (e.g. --seed 7 --set controller.speed_m_s=0.5).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release
out="runs/square_loop"
status=0
build/release/apps/totalsim/totalsim run scenarios/square_loop.yaml --out "$out" "$@" || status=$?
echo "results in $out/:"
ls "$out"
cat "$out/summary.json"
exit "$status"
