#!/usr/bin/env bash
# tools/fuzz.sh FORMAT SECONDS [libFuzzer options...]
#
# Builds the libFuzzer target of one loader (clang, AddressSanitizer + UndefinedBehaviorSanitizer,
# in build-fuzz/) and fuzzes it for SECONDS. FORMAT: corner-log, victoria-isam, victoria-raw,
# mrclam, reference, g2o, or the JSON readers of ocslam-table: results and partial. Seeds are cut at run time from the first lines of the real files
# ($OCSLAM_DATASETS, default ../shared/datasets; data/indoor.clog) and taken from the committed
# corpus tests/corpus/FORMAT; nothing is written into the sources. The growing working corpus and
# any finding (crash-*, leak-*, timeout-*, oom-*) stay in build-fuzz/fuzz-work/FORMAT/.
# Exit status: 0 when no finding, libFuzzer's non-zero status otherwise.
#
# Environment: CXX_FUZZ (default clang++-14 or clang++), OCSLAM_FUZZ_BUILD (default build-fuzz),
# OCSLAM_DATASETS, FUZZ_JOBS (parallel fuzzing processes, default 1), FUZZ_NO_BUILD=1 (run the
# target already in build-fuzz without rebuilding it).
set -euo pipefail

usage() {
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
  exit 2
}
[[ $# -ge 2 ]] || usage
format=$1
seconds=$2
shift 2
case "$format" in
  corner-log | victoria-isam | victoria-raw | mrclam | reference | g2o | results | partial) ;;
  *) echo "fuzz.sh: unknown FORMAT '$format'" >&2; usage ;;
esac
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: SECONDS must be a whole number" >&2; exit 2; }

root=$(cd "$(dirname "$0")/.." && pwd)
cxx=${CXX_FUZZ:-$(command -v clang++-14 || command -v clang++ || true)}
if [[ -z "$cxx" ]]; then
  echo "fuzz.sh: clang++ not found (Debian: apt-get install -y clang-14 libclang-rt-14-dev)" >&2
  exit 3
fi
build=${OCSLAM_FUZZ_BUILD:-$root/build-fuzz}
datasets=${OCSLAM_DATASETS:-$root/../shared/datasets}
id=${format//-/_}

if [[ -z "${FUZZ_NO_BUILD:-}" || ! -x "$build/fuzz/fuzz_$id" ]]; then
  mkdir -p "$build"
  cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DOCSLAM_BUILD_FUZZERS=ON -DBUILD_TESTING=OFF >"$build/configure.log" 2>&1 ||
    { cat "$build/configure.log" >&2; exit 1; }
  cmake --build "$build" --target "fuzz_$id" -j2
fi

work=$build/fuzz-work/$format
seeds=$work/seeds
mkdir -p "$work/corpus" "$seeds"
rm -f "$seeds"/*

# seed NAME SELECTOR_BYTE FILE LINES: the first LINES lines of FILE (if it exists), prefixed
# with the selector byte for the folder formats (fuzz/loader_fuzz.h: it picks the file).
seed() {
  local name=$1 selector=$2 file=$3 lines=$4
  [[ -f "$file" ]] || return 0
  {
    [[ -n "$selector" ]] && printf "\\x$selector"
    head -n "$lines" "$file"
  } >"$seeds/$name"
}
case "$format" in
  corner-log)
    for n in 8 40 200; do seed "indoor-$n" "" "$root/data/indoor.clog" "$n"; done
    ;;
  victoria-isam)
    for n in 5 30 200; do
      seed "vp-cov-$n" "" "$datasets/victoria_park_isam/victoria_park.txt" "$n"
      seed "vp-sqrtinfo-$n" "" "$datasets/victoria_park_isam/victoriaPark_isam_sqrtinfo.txt" "$n"
    done
    ;;
  victoria-raw)
    for n in 6 30; do
      seed "odometry-$n" 00 "$datasets/victoria_park_raw/vp_odometry.txt" "$n"
      seed "laser-$n" 01 "$datasets/victoria_park_raw/vp_laser_trees.txt" "$n"
      seed "gps-$n" 02 "$datasets/victoria_park_raw/vp_gps.txt" "$n"
    done
    ;;
  mrclam)
    for set in mrclam7 mrclam1; do
      for n in 8 40; do
        seed "$set-barcodes-$n" 00 "$datasets/$set/Barcodes.dat" "$n"
        seed "$set-landmarks-$n" 01 "$datasets/$set/Landmark_Groundtruth.dat" "$n"
        seed "$set-odometry-$n" 02 "$datasets/$set/Robot1_Odometry.dat" "$n"
        seed "$set-measurement-$n" 03 "$datasets/$set/Robot1_Measurement.dat" "$n"
        seed "$set-groundtruth-$n" 04 "$datasets/$set/Robot1_Groundtruth.dat" "$n"
      done
    done
    ;;
  reference)
    # No reference file ships with the datasets: make one from the TRUTH lines of indoor.clog.
    for n in 5 40; do
      {
        echo "FORMAT ocslam-reference 1"
        awk -v n="$n" '$1 == "TRUTH" && k++ < n {
          print "POSE", $2, $3, $4, $5; print "POSE_COV", $2, "1e-4 0 0 1e-4 0 1e-5" }' \
          "$root/data/indoor.clog"
        awk -v n="$n" '$1 == "TRUTH_CORNER" && k++ < n {
          print "LANDMARK", $2, $3, $4; print "LANDMARK_COV", $2, "0.01 0 0.01" }' \
          "$root/data/indoor.clog"
      } >"$seeds/indoor-truth-$n"
    done
    ;;
  g2o)
    # No g2o file ships with the datasets: the committed corpus tests/corpus/g2o is the seed.
    ;;
  results | partial)
    # A folder of the committed corpus is one multi-file case (several results, or the shards of
    # one study): joined with form feeds, it is one input (fuzz/json_fuzz.h).
    for dir in "$root/tests/corpus/$format"/*/; do
      [[ -d "$dir" ]] || continue
      files=("$dir"*)
      {
        for ((i = 0; i < ${#files[@]}; i++)); do
          [[ $i -gt 0 ]] && printf '\f'
          cat "${files[$i]}"
        done
      } >"$seeds/joined-$(basename "$dir")"
    done
    ;;
esac

# The seeds of the folder formats in the committed corpus are whole folders: the fuzzer reads
# their files as they are (without a selector byte), which still exercises the parsers.
# The inputs are written to a file per execution: on tmpfs that costs microseconds.
if [[ -z "${TMPDIR:-}" && -d /dev/shm && -w /dev/shm ]]; then export TMPDIR=/dev/shm; fi
parallel=()
jobs=${FUZZ_JOBS:-1}
[[ "$jobs" -gt 1 ]] && parallel=(-jobs="$jobs" -workers="$jobs")
set +e
"$build/fuzz/fuzz_$id" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -max_len=4096 "${parallel[@]}" \
  -dict="$root/fuzz/dicts/$format.dict" -artifact_prefix="$work/" "$@" \
  "$work/corpus" "$seeds" "$root/tests/corpus/$format"
status=$?
set -e
ls "$work" | grep -E '^(crash|leak|timeout|oom|slow-unit)-' >/dev/null 2>&1 &&
  echo "fuzz.sh: findings in $work/" >&2
exit $status
