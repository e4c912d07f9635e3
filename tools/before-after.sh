#!/usr/bin/env bash
# Runs the five studies a refactor must leave unchanged (CONTRIBUTING.md, "Refactors") into
# OUT_DIR with the apps of BUILD_DIR. Compare two such folders with tools/compare_results.py.
#
#   tools/before-after.sh BUILD_DIR OUT_DIR
#
# The studies: the Table I Monte Carlo (10 runs, seed 7), Table II (4 runs, seed 3), the
# Victoria Park graph and the indoor corner log (every estimator and isam-like), Victoria Park
# raw (1500 scans, every estimator, with association), and two MAP references (the Victoria
# Park graph, mrclam7 robot 1 cut to 5000 poses). Datasets come from $OCSLAM_DATASETS
# (default ../shared/datasets beside the repository). Two simulated recordings (Table I and
# indoor) check the simulator's random numbers.
set -euo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: $0 BUILD_DIR OUT_DIR" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$1" && pwd)
out=$2
data=${OCSLAM_DATASETS:-$here/../shared/datasets}
mkdir -p "$out"
apps=$build/apps
run() {
  echo "+ $*" >&2
  "$@" > /dev/null
}
run "$apps/ocslam-montecarlo" -q --scenario table1 -m 10 -s 7 -t 1 --json "$out/table1.json"
run "$apps/ocslam-montecarlo" -q --scenario table2 -m 4 -s 3 -t 1 --json "$out/table2.json"
run "$apps/ocslam-replay" -q -i "$data/victoria_park_isam/victoria_park.txt" -f all,isam-like \
  --json "$out/vp_graph.json" -o "$out/vp_graph"
run "$apps/ocslam-replay" -q -i "$here/data/indoor.clog" -f all,isam-like \
  --json "$out/indoor.json" -o "$out/indoor"
run "$apps/ocslam-replay" -q -i "$data/victoria_park_raw" --max-poses 1500 -f all \
  --json "$out/vp_raw.json" -o "$out/vp_raw"
run "$apps/ocslam-map" -q -i "$data/victoria_park_isam/victoria_park.txt" \
  --out "$out/vp_graph.map" --json "$out/vp_graph_map.json"
run "$apps/ocslam-map" -q -i "$data/mrclam7" --robot 1 --max-poses 5000 \
  --out "$out/mrclam7_r1.map" --json "$out/mrclam7_r1_map.json"
run "$apps/ocslam-simulate" -q --scenario table1 --seed 7 --out "$out/table1_seed7.clog"
run "$apps/ocslam-simulate" -q --scenario indoor --seed 3 --out "$out/indoor_seed3.clog"
echo "wrote $out" >&2
