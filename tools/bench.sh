#!/usr/bin/env bash
# Builds ocslam with the benchmarks (-DOCSLAM_BUILD_BENCHMARKS=ON, Release) in build-bench/ and
# runs both: ocslam-perf (the Victoria Park, scaling and peak-memory table with ratios, every
# figure from the same run) and ocslam-bench (Google Benchmark micro figures).
#
#   tools/bench.sh                 build, then ocslam-perf, the app timings and ocslam-bench
#   tools/bench.sh --perf-only     only ocslam-perf (extra arguments after -- go to it)
#   tools/bench.sh --apps-only     only the app timings: ocslam-map on the Victoria Park graph
#                                  with both linear solvers, isam-like on the graph, the raw
#                                  log and MRCLAM, the 50-run Table I Monte Carlo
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
run_apps=1
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --perf-only) run_bench=0; run_apps=0 ;;
    --bench-only) run_perf=0; run_apps=0 ;;
    --apps-only) run_perf=0; run_bench=0 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DOCSLAM_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS" --target ocslam-perf ocslam-bench ocslam-map \
  ocslam-montecarlo
datasets=${OCSLAM_DATASETS:-$(pwd)/../shared/datasets}

echo "== machine: $(nproc) processors; $(lscpu | sed -n 's/^Model name: *//p')"
if [ "$run_perf" = 1 ]; then
  "$BUILD_DIR/bench/ocslam-perf" "${extra[@]}"
fi
if [ "$run_apps" = 1 ]; then
  # Whole-command wall time (bash's clock) beside the apps' own figures.
  graph=$datasets/victoria_park_isam/victoria_park.txt
  if [ -f "$graph" ]; then
    for solver in sparse-normal-cholesky sparse-schur; do
      echo "== batch MAP, Victoria Park graph, --solver $solver (init oc-ekf)"
      start=$(date +%s.%N)
      "$BUILD_DIR/apps/ocslam-map" --input "$graph" --solver "$solver" -q |
        grep -E '^(iterations|final cost|normalised chi2|wall time)'
      echo "   command wall $(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }') s"
    done
  else
    echo "== batch MAP: $graph not found, skipped"
  fi
  # The incremental smoother (docs/performance.md, 4b): estimator CPU and its split (-v
  # counters: batch steps, covariance recovery; the rest is the incremental updates), peak RSS.
  raw=$datasets/victoria_park_raw
  mrclam=$datasets/mrclam7
  for run in "graph|$graph|" "raw|$raw|" \
    "mrclam7 robot 1|$mrclam|--robot 1 --known-landmarks 6,9,11,16,19 --odometry-scale auto"; do
    IFS='|' read -r label input opts <<< "$run"
    if [ -e "$input" ]; then
      echo "== isam-like, $label"
      # shellcheck disable=SC2086
      /usr/bin/time -f "   peak RSS %M KiB" "$BUILD_DIR/apps/ocslam-replay" -i "$input" $opts \
        -f isam-like -v 2>&1 | grep -E 'batch_steps =|gauss_newton|chord|batch_cpu_s|covariance_cpu_s|ceres_fallbacks|position RMSE|Total CPU|peak RSS' |
        sed 's/^.*isam-like: /   /'
    else
      echo "== isam-like: $input not found, skipped"
    fi
  done
  echo "== Monte Carlo Table I, 50 runs, all estimators, --threads 2"
  start=$(date +%s.%N)
  "$BUILD_DIR/apps/ocslam-montecarlo" --scenario table1 --runs 50 --seed 1 --threads 2 -q |
    grep -E 'CPU|wall|RMSE|NEES' || true
  echo "   command wall $(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }') s"
fi
if [ "$run_bench" = 1 ]; then
  "$BUILD_DIR/bench/ocslam-bench" --benchmark_min_time=0.2 "${extra[@]}"
fi
