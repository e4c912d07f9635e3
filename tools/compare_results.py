#!/usr/bin/env python3
"""Compares two folders written by tools/before-after.sh (CONTRIBUTING.md, "Refactors").

   tools/compare_results.py BEFORE_DIR AFTER_DIR

JSON files are compared value by value, leaving out timing fields (CPU and wall times, the
version); every other file byte by byte, leaving out comment lines that name the folder.
Prints each difference and exits 1 when there is one, 0 when the folders agree.
"""
import json
import math
import os
import sys

# Keys whose values are times (they move from run to run) or the writer's version.
TIMING_KEYS = {
    "association_cpu_s", "batch_cpu_s", "covariance_cpu_s", "cpu_time_per_run_s",
    "cpu_time_s", "incremental_cpu_s", "solve_time_s", "wall_time_s", "version",
}


def compare_json(a, b, path, out):
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if key in TIMING_KEYS or key.endswith("_cpu_s"):
                continue
            if key not in a or key not in b:
                out.append(f"{path}/{key}: only in {'after' if key in b else 'before'}")
                continue
            compare_json(a[key], b[key], f"{path}/{key}", out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} entries before, {len(b)} after")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            compare_json(x, y, f"{path}[{i}]", out)
    elif isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return
    elif a != b or type(a) is not type(b):
        out.append(f"{path}: {a!r} before, {b!r} after")


def text_lines(path, root):
    with open(path, "rb") as f:
        lines = f.read().split(b"\n")
    # A comment naming the folder the run wrote into is not a result.
    return [l for l in lines if not (l.startswith(b"#") and root.encode() in l)]


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    before, after = argv[1], argv[2]
    differences = []
    names = set()
    for root, label in ((before, "before"), (after, "after")):
        for d, _, files in os.walk(root):
            for f in files:
                names.add(os.path.relpath(os.path.join(d, f), root))
    for name in sorted(names):
        a, b = os.path.join(before, name), os.path.join(after, name)
        if not os.path.exists(a) or not os.path.exists(b):
            differences.append(f"{name}: only in {'after' if os.path.exists(b) else 'before'}")
            continue
        if name.endswith(".json"):
            found = []
            with open(a) as fa, open(b) as fb:
                compare_json(json.load(fa), json.load(fb), "", found)
            differences += [f"{name}:{d}" for d in found]
        elif text_lines(a, before) != text_lines(b, after):
            differences.append(f"{name}: contents differ")
    for d in differences:
        print(d)
    print(f"{len(names)} files compared, {len(differences)} differences", file=sys.stderr)
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
