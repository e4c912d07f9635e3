#!/usr/bin/env bash
# tools/table3.sh [--datasets DIR] [--out DIR] [--known LIST] [--known-for NAME=LIST]
#                 [--filters LIST] [--isam] [--robots LIST] [--jobs N] [--no-plots]
#                 [--max-poses N] [FOLDER...]
#
# The paper's Table III on real indoor data (docs/datasets.md, "Table III on MRCLAM"): for every
# MRCLAM folder (default: DIR/mrclam7 and DIR/mrclam1) and every robot 1-5,
#   1. ocslam-map with the surveyed landmarks LIST as KNOWN priors and the odometry calibrated
#      on the other robots' Vicon (--odometry-scale auto; as recorded when the folder has no
#      Vicon, and START then resected from the KNOWN landmarks) and the noise fitted on the
#      other robots' Vicon (--mrclam-noise auto; mrclam7's fixed figures without Vicon), with
#      the MAP's own error against Vicon when there is one;
#   2. ocslam-replay of every filter scored against that MAP (the landmarks not given as KNOWN)
#      and, when the folder has Vicon, against Vicon;
# then one Markdown table per folder and reference (ocslam-table over the robots, mean ± std and
# median) with the paper's Table III beside it, and the MAP's error per robot. A robot whose MAP
# did not converge is listed as such and left out of the scores against the MAP. With
# python3-matplotlib, each robot's trajectories over its Vicon track in OUT/<folder>_r<N>.plots/.
# Writes OUT/table3.md (printed too; it ends with the condensed table of tools/table3_summary.py)
# and every JSON and reference beside it. Options:
#   --datasets DIR       the datasets folder (default $OCSLAM_DATASETS or ../shared/datasets)
#   --out DIR            output folder (default table3)
#   --known LIST         KNOWN landmark subjects (default 6,9,11,16,19)
#   --known-for NAME=LIST  KNOWN landmarks for the folder named NAME only (repeatable; default
#                        mrclam1=6,9,16,19: that copy's survey has subjects 11 and 17 swapped,
#                        docs/datasets.md)
#   --filters LIST       the estimators (default std-ekf,fej-ekf,oc-ekf,std-ukf,oc-ukf)
#   --isam               also the isam-like smoother, as its own estimator (slow: minutes of
#                        CPU per robot, docs/datasets.md)
#   --robots LIST        the robots (default 1 2 3 4 5)
#   --jobs N             robots run in parallel (default 2; each process is single-threaded,
#                        so the results do not depend on N)
#   --no-plots           no trajectory plots (they take most of the time on mrclam7)
#   --max-poses N        only the first N poses of each robot (a quick look; default all)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${OCSLAM_BIN:-$root/build/apps}"
datasets="${OCSLAM_DATASETS:-$root/../shared/datasets}"
out=table3
known=6,9,11,16,19
filters=std-ekf,fej-ekf,oc-ekf,std-ukf,oc-ukf
isam=0
plots=1
limit=()
robots="1 2 3 4 5"
jobs=2
declare -A known_for=([mrclam1]=6,9,16,19)
folders=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --datasets) datasets="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --known) known="$2"; shift 2 ;;
    --known-for)
      [[ "$2" == *=* ]] || { echo "table3.sh: --known-for expects NAME=LIST" >&2; exit 2; }
      known_for["${2%%=*}"]="${2#*=}"; shift 2 ;;
    --filters) filters="$2"; shift 2 ;;
    --isam) isam=1; shift ;;
    --robots) robots="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --no-plots) plots=0; shift ;;
    --max-poses) limit=(--max-poses "$2"); shift 2 ;;
    -h|--help) sed -n '2,34p' "$0"; exit 0 ;;
    -*) echo "table3.sh: unknown option $1" >&2; exit 2 ;;
    *) folders+=("$1"); shift ;;
  esac
done
[[ ${#folders[@]} -gt 0 ]] || folders=("$datasets/mrclam7" "$datasets/mrclam1")
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "table3.sh: --jobs expects a positive integer" >&2; exit 2; }
[[ $isam == 0 ]] || filters="$filters,isam-like"
mkdir -p "$out"
report="$out/table3.md"
tmp="$out/.table3.md.tmp"
start=$(date +%s.%N)
now() { date +%s.%N; }
elapsed() { python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$1" "$2"; }

# One robot: the MAP, then the filters against it (if it converged) and against Vicon. Writes
# TAG.times: "map S", "vs_map S", "vs_vicon S" (wall seconds).
run_robot() {
  local folder=$1 name=$2 r=$3 vicon=$4 scale=$5 kn=$6
  local tag="$out/${name}_r$r" t0 t1 plot=()
  [[ $plots == 0 ]] || plot=(--plot "$tag.plots")
  : > "$tag.times"
  echo "table3.sh: $name robot $r: MAP ..." >&2
  t0=$(now)
  "$bin/ocslam-map" -q -i "$folder" --robot "$r" --known-landmarks "$kn" \
    --odometry-scale "$scale" --mrclam-noise auto "${limit[@]}" --out "$tag.ref" --json "$tag.map.json" > "$tag.map.txt"
  t1=$(now); echo "map $(elapsed "$t0" "$t1")" >> "$tag.times"
  rm -f "$tag.vs_map.json"
  if python3 -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))['converged'] else 1)" \
      "$tag.map.json"; then
    echo "table3.sh: $name robot $r: filters vs MAP ..." >&2
    t0=$(now)
    "$bin/ocslam-replay" -q -i "$folder" --robot "$r" --known-landmarks "$kn" \
      --odometry-scale "$scale" --mrclam-noise auto "${limit[@]}" -f "$filters" -r "$tag.ref" --landmarks unknown \
      --json "$tag.vs_map.json" > /dev/null
    t1=$(now); echo "vs_map $(elapsed "$t0" "$t1")" >> "$tag.times"
  else
    echo "table3.sh: $name robot $r: the MAP did not converge; not used as a reference" >&2
  fi
  if [[ $vicon == 1 ]]; then
    echo "table3.sh: $name robot $r: filters vs Vicon ..." >&2
    t0=$(now)
    "$bin/ocslam-replay" -q -i "$folder" --robot "$r" --known-landmarks "$kn" \
      --odometry-scale "$scale" --mrclam-noise auto "${limit[@]}" -f "$filters" --landmarks unknown \
      --json "$tag.vs_vicon.json" "${plot[@]}" > /dev/null
    t1=$(now); echo "vs_vicon $(elapsed "$t0" "$t1")" >> "$tag.times"
  fi
}

{
  echo "# Table III on MRCLAM"
  echo
  echo "Generated by tools/table3.sh on $(date -u +%Y-%m-%d) on $(nproc) cores ($jobs robots at a"
  echo "time); estimators $filters. Each cell: mean ± sample std over the robots (median in brackets)."
  echo
} > "$tmp"
# Every robot of every folder in one pool of --jobs processes, then the tables.
declare -A folder_kn folder_vicon folder_scale folder_robots
for folder in "${folders[@]}"; do
  name=$(basename "$folder")
  [[ -d "$folder" ]] || continue
  kn="${known_for[$name]:-$known}"
  vicon=0
  ls "$folder"/Robot*_Groundtruth.dat > /dev/null 2>&1 && vicon=1
  scale=auto
  [[ $vicon == 1 ]] || scale=1,1
  folder_kn[$name]=$kn folder_vicon[$name]=$vicon folder_scale[$name]=$scale folder_robots[$name]=
  for r in $robots; do
    [[ -f "$folder/Robot${r}_Odometry.dat" ]] || continue
    folder_robots[$name]+="$r "
    while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do wait -n || true; done
    rm -f "$out/${name}_r$r.ok"
    (run_robot "$folder" "$name" "$r" "$vicon" "$scale" "$kn"; touch "$out/${name}_r$r.ok") &
  done
done
wait
for folder in "${folders[@]}"; do
  name=$(basename "$folder")
  [[ -d "$folder" ]] || continue
  for r in ${folder_robots[$name]}; do
    [[ -f "$out/${name}_r$r.ok" ]] || { echo "table3.sh: $name robot $r failed (see above)" >&2; exit 1; }
    rm -f "$out/${name}_r$r.ok"
  done
done
runs_wall=$(elapsed "$start" "$(now)")
for folder in "${folders[@]}"; do
  name=$(basename "$folder")
  if [[ ! -d "$folder" ]]; then
    echo "## $name: absent ($folder), skipped" >> "$tmp"
    echo >> "$tmp"
    continue
  fi
  kn=${folder_kn[$name]} vicon=${folder_vicon[$name]} scale=${folder_scale[$name]}
  read -r -a present <<< "${folder_robots[$name]}"
  map_results=() vs_map=() vs_vicon=() unconverged=()
  for r in "${present[@]}"; do
    tag="$out/${name}_r$r"
    map_results+=("$tag.map.json")
    if [[ -f "$tag.vs_map.json" ]]; then vs_map+=("$tag.vs_map.json"); else unconverged+=("$r"); fi
    [[ $vicon == 0 ]] || vs_vicon+=("$tag.vs_vicon.json")
  done
  {
    echo "## $name (KNOWN landmarks $kn; odometry scale: $scale; noise: --mrclam-noise auto)"
    echo
    echo "### Against the MAP (landmarks not given as KNOWN)"
    echo
    if [[ ${#unconverged[@]} -gt 0 ]]; then
      echo "**The MAP did not converge on robot(s) ${unconverged[*]}: not used as a reference, left out here.**"
      echo
    fi
    if [[ ${#vs_map[@]} -gt 0 ]]; then "$bin/ocslam-table" "${vs_map[@]}"; else echo "(no converged MAP)"; fi
    echo
    if [[ $vicon == 1 ]]; then
      echo "### Against Vicon (no alignment)"
      echo
      [[ $plots == 0 ]] || { echo "Trajectories over the Vicon track: \`${name}_r<N>.plots/\`."; echo; }
      "$bin/ocslam-table" "${vs_vicon[@]}"
      echo
    fi
    echo "### The MAP's own error against Vicon, and the wall time of each step"
    echo
    python3 - "${map_results[@]}" <<'PY'
import json, sys
print("| robot | poses | converged | final cost | normalised chi2 | position RMSE (m) | heading RMSE (rad) | landmark RMSE (m) | SE(2)-aligned position RMSE (m) | MAP solve (s) | wall: MAP / vs MAP / vs Vicon (s) |")
print("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---|")
for path in sys.argv[1:]:
    j = json.load(open(path))
    e = j.get("truth_error")
    robot = path.rsplit("_r", 1)[1].split(".")[0]
    times = dict(line.split() for line in open(path[: -len(".map.json")] + ".times"))
    wall = " / ".join(times.get(k, "-") for k in ("map", "vs_map", "vs_vicon"))
    f = lambda k: "-" if not e or e.get(k) is None else f"{e[k]:.4f}"
    print(f"| {robot} | {j['poses']} | {'yes' if j['converged'] else '**no**'} | "
          f"{j['final_cost']:.2f} | {j['normalised_chi2']:.3f} | {f('position_rmse_m')} | "
          f"{f('heading_rmse_rad')} | {f('landmark_rmse_m')} | {f('aligned_position_rmse_m')} | "
          f"{j['solve_time_s']:.2f} | {wall} |")
PY
    echo
  } >> "$tmp"
done
{
  echo "## Summary (the condensed table of docs/datasets.md; tools/table3_summary.py)"
  echo
  names=()
  for folder in "${folders[@]}"; do [[ -d "$folder" ]] && names+=("$(basename "$folder")"); done
  [[ ${#names[@]} -eq 0 ]] || python3 "$root/tools/table3_summary.py" "$out" "${names[@]}"
  echo
} >> "$tmp"
cat >> "$tmp" <<'EOF'
## The paper's Table III (its own indoor run against its MAP)

| | Std-EKF | OC-EKF | Std-UKF | OC-UKF | iSAM |
|---|---|---|---|---|---|
| Robot position RMSE (m) | 0.7323 | 0.5896 | 0.7268 | 0.5384 | 0.6108 |
| Robot heading RMSE (rad) | 0.0512 | 0.0392 | 0.0508 | 0.0349 | 0.0388 |
| Robot pose NEES | 6.0939 | 3.4575 | 6.0307 | 4.5442 | 9.1270 |
| Landmark position RMSE (m) | 0.9929 | 0.8438 | 0.9894 | 0.8183 | 0.6528 |
| Landmark position NEES | 7.3180 | 6.0354 | 7.2928 | 7.0123 | 9.6627 |
| Total CPU time (s) | 304.761 | 304.251 | 306.689 | 307.930 | 350.379 |
EOF
echo >> "$tmp"
echo "Wall time of this run: $(elapsed "$start" "$(now)") s ($runs_wall s for the robots' runs, the rest for the tables)." >> "$tmp"
mv "$tmp" "$report"
cat "$report"
