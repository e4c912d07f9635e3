#!/usr/bin/env python3
"""The condensed Table III of docs/datasets.md, from the JSON files tools/table3.sh wrote.

  table3_summary.py OUT FOLDER...

For each FOLDER name (e.g. mrclam7), reads OUT/<folder>_r<N>.vs_map.json, .vs_vicon.json and
.map.json and prints one Markdown table: a row per metric, a column per estimator, each cell the
mean over the robots whose run was scored (median in brackets), with the paper's Table III in
the last column. A robot whose MAP did not converge has no .vs_map.json and is counted as such.
Only the standard library is needed.
"""

import glob
import json
import os
import re
import statistics
import sys

PAPER = {  # the paper's Table III: Std-EKF / OC-EKF / Std-UKF / OC-UKF / iSAM
    "vs MAP: position RMSE (m)": "0.73 / 0.59 / 0.73 / 0.54 / 0.61",
    "vs MAP: pose NEES": "6.1 / 3.5 / 6.0 / 4.5 / 9.1",
    "vs MAP: landmark RMSE (m)": "0.99 / 0.84 / 0.99 / 0.82 / 0.65",
    "CPU per robot (s)": "305 / 304 / 307 / 308 / 350 (whole run)",
}


def fmt(values, digits):
    if not values:
        return "-"
    mean, median = statistics.mean(values), statistics.median(values)
    if digits == 0 or max(abs(mean), abs(median)) >= 10:
        return f"{mean:.0f} ({median:.0f})"
    return f"{mean:.{digits}f} ({median:.{digits}f})"


def robots(out, folder):
    found = []
    for path in glob.glob(os.path.join(out, f"{folder}_r*.map.json")):
        m = re.search(r"_r(\d+)\.map\.json$", path)
        if m:
            found.append(int(m.group(1)))
    return sorted(found)


def load(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return {e["name"]: e for e in json.load(f)["filters"]}


def summary(out, folder):
    rs = robots(out, folder)
    if not rs:
        return f"(no results for {folder} in {out})\n"
    base = [os.path.join(out, f"{folder}_r{r}") for r in rs]
    vs_map = [load(b + ".vs_map.json") for b in base]
    vs_vicon = [load(b + ".vs_vicon.json") for b in base]
    names = []
    for runs in vs_map + vs_vicon:
        for name in runs or {}:
            if name not in names:
                names.append(name)
    unconverged = [r for r, runs in zip(rs, vs_map) if runs is None]
    have_vicon = any(v is not None for v in vs_vicon)

    def column(runs_list, name, key):
        return [runs[name][key] for runs in runs_list
                if runs and name in runs and runs[name].get(key) is not None]

    rows = [
        ("vs MAP: position RMSE (m)", vs_map, "robot_position_rmse_m", 2),
        ("vs MAP: pose NEES", vs_map, "robot_pose_nees", 1),
        ("vs MAP: landmark RMSE (m)", vs_map, "landmark_position_rmse_m", 2),
    ]
    if have_vicon:
        rows.append(("vs Vicon: position RMSE (m)", vs_vicon, "robot_position_rmse_m", 2))
    lines = [f"| {folder} ({len(rs)} robots) | " + " | ".join(names) + " | paper: Std-EKF / "
             "OC-EKF / Std-UKF / OC-UKF / iSAM |",
             "|---|" + "---|" * len(names) + "---|"]
    for label, runs_list, key, digits in rows:
        cells = [fmt(column(runs_list, n, key), digits) for n in names]
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {PAPER.get(label, '-')} |")
    failed = []
    for n in names:
        count = sum(1 for runs in vs_map + vs_vicon
                    if runs and n in runs and runs[n].get("failure"))
        failed.append(str(count))
    lines.append("| failed runs (vs MAP + vs Vicon) | " + " | ".join(failed) + " | - |")
    cpu = [fmt(column(vs_map + vs_vicon, n, "cpu_time_s"), 2) for n in names]
    lines.append("| CPU per robot (s) | " + " | ".join(cpu) + f" | {PAPER['CPU per robot (s)']} |")
    text = "\n".join(lines) + "\n"
    if unconverged:
        text += (f"\nThe MAP did not converge on robot(s) {', '.join(map(str, unconverged))}: "
                 "left out of the scores against the MAP.\n")
    maps = []
    for b in base:
        with open(b + ".map.json") as f:
            maps.append(json.load(f))
    errors = [m["truth_error"]["position_rmse_m"] for m in maps if m.get("truth_error")]
    solve = [m["solve_time_s"] for m in maps]
    text += (f"\nMAPs: {sum(1 for m in maps if m['converged'])} of {len(maps)} converged, "
             f"normalised chi2 {min(m['normalised_chi2'] for m in maps):.2f}-"
             f"{max(m['normalised_chi2'] for m in maps):.2f}, solve "
             f"{min(solve):.1f}-{max(solve):.1f} s")
    if errors:
        text += ", position RMSE against Vicon " + ", ".join(f"{e:.3f}" for e in errors) + " m"
    return text + ".\n"


def main():
    if len(sys.argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out = sys.argv[1]
    print("\n".join(summary(out, folder) for folder in sys.argv[2:]), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
