#!/usr/bin/env bash
# Checks that every C, C++ source and header tracked by git is formatted as .clang-format says
# (Debian 12's clang-format 14, the version .clang-format targets). Lists the files that differ
# and exits 1; exits 0 when all are clean. Run `scripts/check_format.sh --fix` to format them.
set -uo pipefail
cd "$(dirname "$0")/.."
cf="$(command -v clang-format-14 || command -v clang-format || true)"
if [ -z "$cf" ]; then
  echo "check_format: clang-format is not installed (scripts/setup.sh installs it)" >&2
  exit 1
fi
mapfile -t files < <(git ls-files '*.c' '*.cpp' '*.h' '*.hpp')
if [ "${1:-}" = "--fix" ]; then
  "$cf" -i "${files[@]}"
  exit 0
fi
# One clang-format for every file (a process per file was 27 s of the test run, against 1 s);
# only when it finds a difference, a run per file lists which ones.
bad=()
if ! "$cf" --dry-run --Werror "${files[@]}" >/dev/null 2>&1; then
  for f in "${files[@]}"; do
    "$cf" --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
  done
  if [ ${#bad[@]} -eq 0 ]; then
    echo "check_format: $cf failed on the list of ${#files[@]} files, but on none of them alone" >&2
    exit 1
  fi
fi
if [ ${#bad[@]} -gt 0 ]; then
  echo "check_format: ${#bad[@]} of ${#files[@]} files differ from .clang-format ($("$cf" --version)):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "fix with: scripts/check_format.sh --fix" >&2
  exit 1
fi
echo "check_format: all ${#files[@]} files match .clang-format"
