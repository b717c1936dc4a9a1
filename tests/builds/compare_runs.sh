#!/usr/bin/env bash
# Determinism across builds: runs one scenario with the same seed through two totalsim binaries
# (e.g. the release build and the ASan + UBSan build) and requires byte-identical trajectories
# and final state hashes.
# Usage: tests/builds/compare_runs.sh REFERENCE_TOTALSIM TESTED_TOTALSIM SCENARIO [SECONDS]
# Exit 0 identical, 1 different (the first differing lines are printed), 2 usage, 77 (skip)
# when the reference binary is not built.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 REFERENCE_TOTALSIM TESTED_TOTALSIM SCENARIO [SECONDS]" >&2
  exit 2
fi
reference="$1" tested="$2" scenario="$3" seconds="${4:-60}"
if [ ! -x "$reference" ]; then
  echo "compare_runs: SKIP: the reference build $reference is not built" >&2
  exit 77
fi
[ -x "$tested" ] || { echo "compare_runs: $tested is not an executable" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# Exit 1 (an expect: criterion failed) still writes the run; only a crash or bad input stops us.
run() {
  local status=0
  "$1" run "$scenario" --out "$2" --seed 7 --set "duration_s=$seconds" --no-render --quiet || status=$?
  if [ "$status" -gt 1 ]; then
    echo "compare_runs: $1 exited with status $status" >&2
    exit 1
  fi
}
run "$reference" "$work/reference"
run "$tested" "$work/tested"
for file in trajectory.csv true.tum estimate.tum odometry.tum; do
  if ! cmp -s "$work/reference/$file" "$work/tested/$file"; then
    echo "compare_runs: $file differs between $reference and $tested:" >&2
    diff <(head -c 200000 "$work/reference/$file") <(head -c 200000 "$work/tested/$file") | head -n 6 >&2
    exit 1
  fi
done
hash() { grep -o '"final_state_hash"[^,}]*' "$1/summary.json"; }
if [ "$(hash "$work/reference")" != "$(hash "$work/tested")" ]; then
  echo "compare_runs: final_state_hash differs: $(hash "$work/reference") vs $(hash "$work/tested")" >&2
  exit 1
fi
echo "compare_runs: identical trajectories ($(wc -l < "$work/reference/trajectory.csv") rows) and $(hash "$work/reference")"
