#!/usr/bin/env bash
# tools/fuzz-smoke.sh [SECONDS]
#
# A short fuzzing run of every loader and of the JSON readers of ocslam-table (default 10 s each) through tools/fuzz.sh, for a quick
# check after touching a loader. Skips cleanly (exit 0, a message) when clang is absent, so it
# can run anywhere; fails when a target finds something.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-10}
if ! command -v "${CXX_FUZZ:-clang++-14}" >/dev/null 2>&1 && ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz-smoke: clang++ not found, skipped (Debian: apt-get install -y clang-14 libclang-rt-14-dev)"
  exit 0
fi
status=0
for format in corner-log victoria-isam victoria-raw mrclam reference g2o results partial; do
  if "$root/tools/fuzz.sh" "$format" "$seconds" >"${TMPDIR:-/tmp}/fuzz-smoke-$format.log" 2>&1; then
    echo "fuzz-smoke: $format: $(grep -o 'Done [0-9]* runs' "${TMPDIR:-/tmp}/fuzz-smoke-$format.log" || echo ok)"
  else
    echo "fuzz-smoke: $format: FAILED, see ${TMPDIR:-/tmp}/fuzz-smoke-$format.log" >&2
    status=1
  fi
done
exit $status
