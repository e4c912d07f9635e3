#!/usr/bin/python3
"""Plots ocslam-observability's CSV over time: per estimator, the nullspace dimension of the
observability matrix (54), the smallest relative singular values that decide it, and the angle
between the weakest three directions and the true unobservable subspace.

    ocslam-observability --input REC --every 50 --csv obs.csv
    tools/plot_observability.py obs.csv --out obs.png
"""

import argparse
import csv
import math
import os
import sys
import tempfile
from collections import defaultdict


def load(path):
    rows = defaultdict(list)
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        need = {"step", "estimator", "nullspace_dim", "sigma_smallest",
                "sigma_3rd_smallest", "sigma_4th_smallest"}
        if reader.fieldnames is None or not need.issubset(reader.fieldnames):
            sys.exit(f"{path}:1: expected an ocslam-observability CSV header with {sorted(need)}")
        for line, r in enumerate(reader, start=2):
            if r.get("failure"):  # the estimator diverged here: no numbers to plot
                continue
            try:
                angle = r.get("weakest3_angle_to_true_rad", "")
                rows[r["estimator"]].append((
                    int(r["step"]), int(r["nullspace_dim"]), float(r["sigma_smallest"]),
                    float(r["sigma_3rd_smallest"]), float(r["sigma_4th_smallest"]),
                    float(angle) if angle else math.nan))
            except (ValueError, KeyError):
                sys.exit(f"{path}:{line}: expected step,estimator,nullspace_dim,numbers")
    for v in rows.values():
        v.sort()
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", help="ocslam-observability --csv output")
    ap.add_argument("--out", required=True, help="image to write (.png, .pdf, .svg)")
    args = ap.parse_args()
    if os.path.abspath(args.out) == os.path.abspath(args.csv):
        sys.exit("--out must differ from the input")
    rows = load(args.csv)
    if not rows:
        sys.exit(f"{args.csv}: no rows")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for name, v in sorted(rows.items()):
        steps = [r[0] for r in v]
        ax[0].step(steps, [r[1] for r in v], where="post", label=name)
        line, = ax[1].semilogy(steps, [max(r[3], 1e-18) for r in v], label=name + " (3rd)")
        ax[1].semilogy(steps, [max(r[4], 1e-18) for r in v], "--", color=line.get_color(),
                       label=name + " (4th)")
        ax[2].plot(steps, [r[5] for r in v], label=name)
    ax[0].set_ylabel("nullspace dimension")
    ax[0].axhline(3, color="k", lw=0.5)
    ax[0].legend(fontsize="small")
    ax[1].set_ylabel("3rd / 4th smallest sigma / sigma_max")
    ax[1].legend(fontsize="x-small", ncol=2)
    ax[2].set_ylabel("angle of weakest 3 to true N (rad)")
    ax[2].set_xlabel("step")
    fig.tight_layout()
    # Atomic: write beside the target, then rename.
    d = os.path.dirname(os.path.abspath(args.out))
    ext = os.path.splitext(args.out)[1] or ".png"
    fd, tmp = tempfile.mkstemp(dir=d, suffix=ext)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=120)
        os.replace(tmp, args.out)
    except BaseException:
        os.unlink(tmp)
        raise


if __name__ == "__main__":
    main()
