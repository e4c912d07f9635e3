#!/usr/bin/env bash
# Builds ocslam with the benchmarks (-DOCSLAM_BUILD_BENCHMARKS=ON, Release) in build-bench/ and
# runs both: ocslam-perf (the Victoria Park, scaling and peak-memory table with ratios, every
# figure from the same run) and ocslam-bench (Google Benchmark micro figures).
#
#   tools/bench.sh                 build, then ocslam-perf and ocslam-bench
#   tools/bench.sh --perf-only     only ocslam-perf (extra arguments after -- go to it)
#   tools/bench.sh --bench-only    only ocslam-bench (extra arguments after -- go to it)
#   BUILD_DIR=dir JOBS=n           build folder (default build-bench) and parallel jobs (nproc)
#
# The datasets folder is $OCSLAM_DATASETS, else ../shared/datasets beside the source tree.
# docs/performance.md explains the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build-bench}
JOBS=${JOBS:-$(nproc)}
run_perf=1
run_bench=1
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --perf-only) run_bench=0 ;;
    --bench-only) run_perf=0 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DOCSLAM_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS" --target ocslam-perf ocslam-bench

echo "== machine: $(nproc) processors; $(lscpu | sed -n 's/^Model name: *//p')"
if [ "$run_perf" = 1 ]; then
  "$BUILD_DIR/bench/ocslam-perf" "${extra[@]}"
fi
if [ "$run_bench" = 1 ]; then
  "$BUILD_DIR/bench/ocslam-bench" --benchmark_min_time=0.2 "${extra[@]}"
fi
