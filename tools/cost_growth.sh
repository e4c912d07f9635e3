#!/bin/sh
# CPU time of estimators against trajectory length: replays the first N poses of a recording for
# N = STEP, 2 STEP, ... and prints N, each estimator's total CPU time (the replay table's last
# row) as CSV. The smoother's cost per 1000 steps follows from the differences. An estimator that
# reports batch_cpu_s and covariance_cpu_s among its JSON counters (isam-like) gets one more
# column, NAME_between_s: its CPU time outside the batch steps (the incremental updates).
#   tools/cost_growth.sh BUILD_DIR INPUT "std-ekf,oc-ekf,isam-like" STEP MAX
set -eu
[ $# -eq 5 ] || { echo "usage: $0 BUILD_DIR INPUT FILTERS STEP MAX" >&2; exit 2; }
build=$1 input=$2 filters=$3 step=$4 max=$5
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=$step
while :; do
  [ "$n" -gt "$max" ] && n=$max
  "$build/apps/ocslam-replay" --input "$input" --filters "$filters" --max-poses "$n" \
    --json "$tmp/r.json" >/dev/null 2>&1
  python3 - "$tmp/r.json" "$n" "$step" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
fs = j["filters"]
split = [f for f in fs if "batch_cpu_s" in f.get("counters", {})]
if sys.argv[2] == sys.argv[3]:
    print(",".join(["poses"] + [f["name"] for f in fs] + [f["name"] + "_between_s" for f in split]))
between = [f["cpu_time_s"] - f["counters"]["batch_cpu_s"] - f["counters"]["covariance_cpu_s"]
           for f in split]
print(",".join([sys.argv[2]] + ["%.4f" % f["cpu_time_s"] for f in fs] + ["%.4f" % b for b in between]))
PY
  [ "$n" -ge "$max" ] && break
  n=$((n + step))
done
