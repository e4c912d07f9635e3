#!/usr/bin/env python3
"""Figures from ocslam's CSV outputs (docs/outputs.md), with Debian's python3-matplotlib.

  plot_ocslam.py montecarlo --curves DIR --runs M --out DIR [--title T] [ESTIMATOR...]
      DIR/<estimator>_curves.csv of ocslam-montecarlo --csv-dir (or ocslam-table --merge):
      mc_nees.png       robot pose NEES against time, chi-square 95% band of the M-run
                        average (Figs. 1, 2 of the paper)
      mc_rmse.png       robot position and heading RMSE against time
      mc_landmarks.png  landmark NEES and position RMSE against time
  plot_ocslam.py replay --csv DIR --out DIR [--title T] [--reference KIND] [ESTIMATOR...]
      DIR/<estimator>.csv, <estimator>_landmarks.csv, reference_landmarks.csv of
      ocslam-replay --out-dir:
      replay_trajectory.png          estimated trajectories and maps over the reference
                                     trajectory / GPS points and landmarks (Figs. 3, 5a)
      replay_position_error.png      position error against time (Fig. 5b)
      replay_nees.png                robot pose NEES against time, chi-square(3) 95% band
                                     (Fig. 4a; references with a heading only)
      replay_axis_errors_<est>.png   x, y (and heading) errors with 3-sigma bounds (Fig. 4b)

Only the standard library and matplotlib are needed (the chi-square quantile is computed
here). Exit status 0 on success, 1 if a figure could not be drawn, 2 for bad arguments or
missing/bad CSV files.
"""

import argparse
import csv
import math
import os
import signal
import sys

# The estimators in the order of the paper's tables; others follow alphabetically.
ORDER = ["ideal-ekf", "std-ekf", "fej-ekf", "oc-ekf", "std-ukf", "oc-ukf", "full-ukf"]
REFERENCE_NAMES = {"map": "MAP reference", "truth": "truth", "gps": "GPS"}


def _gamma_p(a, x):
    """Regularised lower incomplete gamma P(a, x) (series / continued fraction)."""
    if x <= 0:
        return 0.0
    gln = math.lgamma(a)
    if x < a + 1:
        term = total = 1.0 / a
        n = a
        for _ in range(10000):
            n += 1
            term *= x / n
            total += term
            if abs(term) < abs(total) * 1e-15:
                break
        return total * math.exp(-x + a * math.log(x) - gln)
    b = x + 1 - a
    c = 1e300
    d = 1 / b
    h = d
    for i in range(1, 10000):
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = 1e-300 if abs(d) < 1e-300 else d
        c = b + an / c
        c = 1e-300 if abs(c) < 1e-300 else c
        d = 1 / d
        delta = d * c
        h *= delta
        if abs(delta - 1) < 1e-15:
            break
    return 1.0 - math.exp(-x + a * math.log(x) - gln) * h


def chi2_quantile(p, dof):
    """The p-quantile of chi-square(dof), by bisection on the CDF."""
    lo, hi = 0.0, max(1.0, dof)
    while _gamma_p(dof / 2, hi / 2) < p:
        hi *= 2
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if _gamma_p(dof / 2, mid / 2) < p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def nees_band(dof, runs, prob=0.95):
    """Two-sided band of the average NEES of `runs` independent runs of dimension `dof`."""
    a = (1 - prob) / 2
    return (chi2_quantile(a, dof * runs) / runs, chi2_quantile(1 - a, dof * runs) / runs)


class InputError(Exception):
    pass


def read_csv(path):
    """Columns of a CSV as lists of floats (None for empty fields)."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise InputError(f"{path}: expected a readable CSV ({e.strerror})")
    if not rows:
        raise InputError(f"{path}:1: expected a header line")
    header, cols = rows[0], {h: [] for h in rows[0]}
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise InputError(f"{path}:{n}: expected {len(header)} fields, found {len(row)}")
        for h, v in zip(header, row):
            try:
                cols[h].append(float(v) if v != "" else None)
            except ValueError:
                raise InputError(f"{path}:{n}: expected a number in column {h}, found '{v}'")
    return cols


def order_names(names):
    return sorted(names, key=lambda n: (ORDER.index(n) if n in ORDER else len(ORDER), n))


def find_estimators(folder, suffix):
    try:
        files = os.listdir(folder)
    except OSError as e:
        raise InputError(f"{folder}: expected a folder of ocslam CSV files ({e.strerror})")
    names = [f[: -len(suffix)] for f in files if f.endswith(suffix)]
    if suffix == ".csv":
        names = [n for n in names if not n.endswith("_landmarks") and not n.endswith("_curves")
                 and n != "reference_landmarks"]
    return order_names(names)


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"figure.dpi": 110, "axes.grid": True, "grid.alpha": 0.3,
                         "legend.fontsize": 8})
    return plt


def _style(i):
    return {"color": f"C{i % 10}", "linewidth": 1.0}


def _legend(ax):
    """Legend outside the axes, right of them, so it hides no curve."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


def _dpi():
    """$OCSLAM_PLOT_DPI (tools/ocslam-report sets it for smaller figures), else 100."""
    try:
        return max(20, min(600, int(os.environ.get("OCSLAM_PLOT_DPI", "100"))))
    except ValueError:
        return 100


def _save(fig, out, name):
    """Writes a figure to a temporary name and renames it, so that a figure is whole or absent
    (an interrupt raises in savefig and the finally clause removes the temporary)."""
    path = os.path.join(out, name)
    tmp = os.path.join(out, f".ocslam-plot-{os.getpid()}-{name}")
    try:
        fig.savefig(tmp, bbox_inches="tight", format="png", dpi=_dpi())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    print(f"wrote {path}")


def _interrupted(sig, _frame):
    """SIGTERM and SIGHUP unwind like Ctrl-C, so that _save removes its temporary."""
    raise KeyboardInterrupt(signal.Signals(sig).name)


def plot_montecarlo(args):
    plt = _plt()
    names = args.estimators or find_estimators(args.curves, "_curves.csv")
    if not names:
        raise InputError(f"{args.curves}: expected <estimator>_curves.csv files")
    data = {n: read_csv(os.path.join(args.curves, n + "_curves.csv")) for n in names}
    title = args.title or "Monte-Carlo study"
    lo, hi = nees_band(3, args.runs)

    fig, ax = plt.subplots(figsize=(8, 4.2))
    for i, n in enumerate(names):
        ax.plot(data[n]["t"], data[n]["pose_nees"], label=n, **_style(i))
    t = data[names[0]]["t"]
    ax.fill_between([t[0], t[-1]], lo, hi, color="0.6", alpha=0.3,
                    label=f"95% band, chi-square(3 x {args.runs}) / {args.runs}")
    ax.axhline(3, color="k", linewidth=0.8, linestyle="--", label="3 (consistent)")
    ax.set_yscale("log")
    ax.set_xlabel(args.time_label)
    ax.set_ylabel("robot pose NEES (3-dof, average over runs)")
    ax.set_title(f"{title}: robot pose NEES, {args.runs} runs")
    _legend(ax)
    _save(fig, args.out, "mc_nees.png")
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for i, n in enumerate(names):
        a1.plot(data[n]["t"], data[n]["position_rmse_m"], label=n, **_style(i))
        a2.plot(data[n]["t"], data[n]["heading_rmse_rad"], label=n, **_style(i))
    a1.set_ylabel("robot position RMSE (m)")
    a2.set_ylabel("robot heading RMSE (rad)")
    a2.set_xlabel(args.time_label)
    a1.set_title(f"{title}: RMSE over {args.runs} runs")
    _legend(a1)
    _save(fig, args.out, "mc_rmse.png")
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for i, n in enumerate(names):
        a1.plot(data[n]["t"], data[n]["landmark_nees"], label=n, **_style(i))
        a2.plot(data[n]["t"], data[n]["landmark_rmse_m"], label=n, **_style(i))
    a1.axhline(2, color="k", linewidth=0.8, linestyle="--", label="2 (consistent)")
    a1.set_yscale("log")
    a1.set_ylabel("landmark NEES (2-dof, mean)")
    a2.set_ylabel("landmark position RMSE (m)")
    a2.set_xlabel(args.time_label)
    a1.set_title(f"{title}: landmarks, {args.runs} runs")
    _legend(a1)
    _save(fig, args.out, "mc_landmarks.png")
    plt.close(fig)

    # Box plots of the per-run values, when the study wrote them (<estimator>_runs.csv).
    runs = {}
    for n in names:
        path = os.path.join(args.curves, n + "_runs.csv")
        if os.path.exists(path):
            cols = read_csv(path)
            keep = [i for i, f in enumerate(cols["failed"]) if not f]
            runs[n] = {k: [cols[k][i] for i in keep] for k in ("robot_pose_nees",
                                                                "robot_position_rmse_m")}
    if runs:
        shown = [n for n in names if n in runs and runs[n]["robot_pose_nees"]]
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7))
        a1.boxplot([runs[n]["robot_pose_nees"] for n in shown], labels=shown, whis=(5, 95))
        a1.set_yscale("log")
        a1.axhline(3, color="k", linewidth=0.8, linestyle="--", label="3 (consistent)")
        a1.axhline(chi2_quantile(0.9999, 3), color="r", linewidth=0.8, linestyle=":",
                   label="chi-square(3) 0.9999 quantile (divergence threshold)")
        a1.set_ylabel("robot pose NEES of each run")
        a1.set_title(f"{title}: per-run values, {args.runs} runs (whiskers 5-95 %)")
        a1.legend(fontsize=8)
        a2.boxplot([runs[n]["robot_position_rmse_m"] for n in shown], labels=shown, whis=(5, 95))
        a2.set_ylabel("robot position RMSE of each run (m)")
        _save(fig, args.out, "mc_per_run.png")
        plt.close(fig)


def _wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def plot_replay(args):
    plt = _plt()
    names = args.estimators or find_estimators(args.csv, ".csv")
    if not names:
        raise InputError(f"{args.csv}: expected <estimator>.csv files")
    data = {n: read_csv(os.path.join(args.csv, n + ".csv")) for n in names}
    title = args.title or "Replay"
    first = data[names[0]]
    scored = "ref_x" in first
    kind = args.reference
    ref_name = REFERENCE_NAMES.get(kind, kind or "reference")
    heading = scored and kind not in ("gps",)

    def lm(path):
        return read_csv(path) if os.path.exists(path) else None

    ref_lm = lm(os.path.join(args.csv, "reference_landmarks.csv"))

    # Trajectories and maps (Figs. 3, 5a).
    fig, ax = plt.subplots(figsize=(8, 7))
    if scored:
        rx = [x for x in first["ref_x"] if x is not None]
        ry = [y for y in first["ref_y"] if y is not None]
        if kind == "gps":
            ax.plot(rx, ry, ".", color="0.45", markersize=2, label="GPS fixes (reference)")
        else:
            ax.plot(rx, ry, color="k", linewidth=1.6, label=ref_name)
    if ref_lm and ref_lm["x"]:
        ax.plot(ref_lm["x"], ref_lm["y"], "k+", markersize=7, label="reference landmarks")
    for i, n in enumerate(names):
        d = data[n]
        ax.plot(d["x"], d["y"], label=n, **_style(i))
        est_lm = lm(os.path.join(args.csv, n + "_landmarks.csv"))
        if est_lm and est_lm["x"]:
            ax.plot(est_lm["x"], est_lm["y"], ".", color=f"C{i % 10}", markersize=3)
    if scored and rx and ry:
        # The reference's extent with a margin of half its size: an estimate that diverged
        # (a failed run keeps its last states in the CSV) must not shrink the others to a dot.
        span = max(max(rx) - min(rx), max(ry) - min(ry), 1.0)
        ax.set_xlim(min(rx) - 0.5 * span, max(rx) + 0.5 * span)
        ax.set_ylim(min(ry) - 0.5 * span, max(ry) + 0.5 * span)
        ax.set_aspect("equal", adjustable="box")
    else:
        ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{title}: trajectories and landmarks (dots: estimated landmarks)")
    _legend(ax)
    _save(fig, args.out, "replay_trajectory.png")
    plt.close(fig)
    if not scored:
        return

    # Position error against time (Fig. 5b).
    fig, ax = plt.subplots(figsize=(8, 4))
    for i, n in enumerate(names):
        d = data[n]
        err = [math.sqrt(e) if e is not None else math.nan for e in d["position_sq_error"]]
        ax.plot(d["t"], err, label=n, **_style(i))  # NaN: a gap in the reference (GPS)
    ax.set_xlabel(args.time_label)
    ax.set_ylabel("robot position error (m)")
    ax.set_title(f"{title}: position error against {ref_name}")
    _legend(ax)
    _save(fig, args.out, "replay_position_error.png")
    plt.close(fig)

    if heading:  # NEES against time (Fig. 4a)
        lo, hi = nees_band(3, 1)
        fig, ax = plt.subplots(figsize=(8, 4))
        for i, n in enumerate(names):
            d = data[n]
            nees = [max(e, 1e-6) if e is not None else math.nan for e in d["pose_nees"]]
            ax.plot(d["t"], nees, label=n, **_style(i))
        t = first["t"]
        ax.fill_between([t[0], t[-1]], lo, hi, color="0.6", alpha=0.3,
                        label="95% band, chi-square(3)")
        ax.set_yscale("log")
        ax.set_xlabel(args.time_label)
        ax.set_ylabel("robot pose NEES (3-dof)")
        ax.set_title(f"{title}: robot pose NEES against {ref_name}")
        _legend(ax)
        _save(fig, args.out, "replay_nees.png")
        plt.close(fig)

    # Per-axis errors with 3-sigma bounds (Fig. 4b), one figure per estimator.
    for i, n in enumerate(names):
        d = data[n]
        axes = [("x", "ref_x", "x", "P_xx", "m"), ("y", "ref_y", "y", "P_yy", "m")]
        if heading:
            axes.append(("heading", "ref_phi", "phi", "P_phiphi", "rad"))
        fig, sub = plt.subplots(len(axes), 1, figsize=(8, 2.4 * len(axes)), sharex=True)
        for a, (label, rc, ec, pc, unit) in zip(sub, axes):
            t, e, s = [], [], []
            for k in range(len(d["t"])):
                r = d[rc][k]
                t.append(d["t"][k])
                s.append(3 * math.sqrt(max(d[pc][k], 0.0)))  # the estimate's own, every step
                if r is None:  # a gap in the reference (GPS): break the error line
                    e.append(math.nan)
                    continue
                err = r - d[ec][k]
                e.append(_wrap(err) if label == "heading" else err)
            a.plot(t, e, color="C0", linewidth=0.9, label="error (reference - estimate)")
            a.plot(t, s, color="C3", linewidth=0.8, linestyle="--", label="+/- 3 sigma")
            a.plot(t, [-v for v in s], color="C3", linewidth=0.8, linestyle="--")
            a.set_ylabel(f"{label} error ({unit})")
        sub[0].set_title(f"{title}: {n} errors and 3-sigma bounds")
        sub[0].legend()
        sub[-1].set_xlabel(args.time_label)
        _save(fig, args.out, f"replay_axis_errors_{n}.png")
        plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="kind", required=True)
    m = sub.add_parser("montecarlo", help="NEES/RMSE curves of a Monte-Carlo study")
    m.add_argument("--curves", required=True, help="folder of <estimator>_curves.csv")
    m.add_argument("--runs", type=int, required=True, help="Monte-Carlo runs (for the band)")
    m.add_argument("--out", required=True, help="folder for the PNGs")
    m.add_argument("--title", default="")
    m.add_argument("--time-label", default="time (s)", help="x-axis label of the t column")
    m.add_argument("estimators", nargs="*")
    r = sub.add_parser("replay", help="trajectory, error and NEES figures of one replay")
    r.add_argument("--csv", required=True, help="folder of ocslam-replay --out-dir")
    r.add_argument("--out", required=True, help="folder for the PNGs")
    r.add_argument("--title", default="")
    r.add_argument("--reference", default="", help="truth | map | gps (GPS: no heading)")
    r.add_argument("--time-label", default="time (s)", help="x-axis label of the t column")
    r.add_argument("estimators", nargs="*")
    args = p.parse_args(argv)
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, _interrupted)
    if args.kind == "montecarlo" and args.runs < 1:
        p.error("--runs must be at least 1")
    try:
        os.makedirs(args.out, exist_ok=True)
        (plot_montecarlo if args.kind == "montecarlo" else plot_replay)(args)
    except InputError as e:
        print(f"plot_ocslam.py: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("plot_ocslam.py: interrupted; unfinished figure removed", file=sys.stderr)
        return 130
    except Exception as e:  # a figure that could not be drawn
        print(f"plot_ocslam.py: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
