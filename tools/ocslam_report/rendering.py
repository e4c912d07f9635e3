"""Writing the report: the sections, the claim table and report.json."""

import json
import os

from . import claims as claims_mod
from .formatting import fmt, ratio, secs, usecs
from .names import ISAM, LABEL, MARKER, METRICS, ORDER, PAPER, PAPER_ROWS
from .provenance import provenance, source_trees
from .runner import by_name
from .studies import SEED, SEED_BLOCKS, SMOOTHERS


def metric(result, name, key, stat="mean"):
    """A metric of one estimator: 'mean' is the study's figure (the paper's average), 'median'
    the median over Monte-Carlo runs (or the one run of a replay)."""
    f = by_name(result).get(name)
    if f is None or f.get("failure"):
        return None
    if stat == "mean" or "median" not in f:
        v = f.get(key)
    else:
        v = f["median"].get(key)
    return v if isinstance(v, (int, float)) else None


def mean_over(results, name, key):
    vals = [metric(r, name, key) for r in results]
    vals = [v for v in vals if v is not None]
    return sum(vals) / len(vals) if vals else None


# ---------------------------------------------------------------------------------------------
# Writing the report.

def cpu_of(res, name):
    f = by_name(res).get(name)
    return None if f is None else f.get("cpu_time_s")


def paper_cell(table, name, i):
    """The paper's figure, as the paper prints it, in brackets."""
    p = PAPER.get(table, {}).get(name)
    return "" if p is None or i >= len(p) else " (%r)" % p[i]


def paper_metric_cell(table, name, i):
    return paper_cell(table, name, i) if i < PAPER_ROWS else ""


def metric_table(res, table, names, extra_rows=(), mc_stats=True):
    est = by_name(res)
    names = [n for n in ORDER if n in names and n in est]
    lines = ["| | " + " | ".join(LABEL[n] for n in names) + " |",
             "|---|" + "---|" * len(names)]
    for i, (key, label, digits) in enumerate(METRICS):
        cells = []
        for n in names:
            f = est[n]
            if f.get("failure"):
                cells.append("failed")
            else:
                cells.append(fmt(f.get(key), digits) + paper_metric_cell(table, n, i))
        lines.append("| %s | %s |" % (label, " | ".join(cells)))
    if mc_stats and "median" in next(iter(est.values()), {}):
        for label, fn in [
            ("Robot pose NEES, median over runs",
             lambda f: fmt(f["median"].get("robot_pose_nees"), 3)),
            ("Robot pose NEES, 95 % / max over runs",
             lambda f: "%s / %s" % (fmt(f["p95"].get("robot_pose_nees"), 3),
                                    fmt(f["max"].get("robot_pose_nees"), 3))),
            ("Robot position RMSE, median over runs",
             lambda f: fmt(f["median"].get("robot_position_rmse_m"), 3)),
            ("Diverged / failed runs (diverged kept in the mean)",
             lambda f: "%d / %d" % (f.get("diverged_runs", 0), f.get("failed_runs", 0))),
            ("Robot pose NEES, mean without diverged",
             lambda f: fmt(f["mean_without_diverged"].get("robot_pose_nees"), 3)),
            ("Steps with pose ANEES in its 95 % interval (consistent: at least 95 %)",
             lambda f: "%.0f %% (%s)" % (100 * f["consistency"]["anees_steps_inside_fraction"],
                                         "yes" if f["consistency"]["consistent"] else "no")),
        ]:
            lines.append("| %s | %s |" % (label, " | ".join(fn(est[n]) for n in names)))
    for label, fn in extra_rows:
        lines.append("| %s | %s |" % (label, " | ".join(fn(est[n]) for n in names)))
    return "\n".join(lines)


# The extra row of a replay table: each estimator's total CPU time.
CPU_ROW = ("Total CPU time", lambda f: secs(f.get("cpu_time_s")))


def paper_way_cpu(f):
    """iSAM 1.6's CPU time as the paper timed iSAM (Table IV: without the marginal covariances
    for data association, and without the association); '-' for the others (isam-like times
    only the recovery at its batch steps, not its marginal's updates between them)."""
    t = claims_mod.cpu_without_covariances(f) if f.get("name") == ISAM else None
    return "-" if t is None else secs(t)


PAPER_WAY_CPU_LABEL = "CPU without marginal covariances and association (the paper's iSAM timing)"


# The figures the report shows; the apps' other outputs in a figure folder (the CSVs behind
# them, the per-estimator axis errors) are removed so that the report stays small.
SHOWN = ("mc_nees.png", "mc_rmse.png", "mc_per_run.png", "replay_trajectory.png",
         "replay_position_error.png", "replay_nees.png", "cost.png")


def tidy_figures(folder):
    for root, _dirs, files in os.walk(folder):
        for f in files:
            if f not in SHOWN:
                os.remove(os.path.join(root, f))


def figures_md(rep, folder, caption):
    d = rep.path("figures", folder)
    if not os.path.isdir(d):
        return ""
    pngs = [f for f in SHOWN if os.path.isfile(os.path.join(d, f))]
    return "".join("\n![%s: %s](figures/%s/%s)\n" % (caption, f[:-4], folder, f) for f in pngs)


def blocks_note(r):
    """What the table shows of a study run in seed blocks."""
    blocks = r.get("blocks") or []
    if len(blocks) < 2:
        return ""
    return ("The table is the seed-%d block; the claims pool the %d blocks (seeds %s, %d runs "
            "in all: json/ holds each)." % (blocks[0].get("seed"), len(blocks), ", ".join(
                str(b.get("seed")) for b in blocks), sum(b.get("runs", 0) for b in blocks)))


def section_table1(rep, md):
    md.append("## Table I: range-and-bearing SLAM, Monte Carlo\n")
    r = rep.data.get("table1")
    if not r or "error" in r:
        md.append("Not run: %s\n" % (r or {}).get("error", "failed"))
        return
    md.append("`ocslam-montecarlo --scenario table1 --runs %d --seed %d%s -f all,%s`: %d "
              "poses per run. Each cell: ocslam (paper). Means as in the paper (over runs and "
              "steps); the median, quantiles and diverged counts are over the runs "
              "(docs/simulation.md, \"Statistics\"). %s\n" % (
                  r["runs"], SEED, " --loops %d" % rep.size("table1_loops") if rep.q else "",
                  SMOOTHERS, r["poses"], blocks_note(r)))
    md.append(metric_table(r, "table1", ORDER))
    md.append(figures_md(rep, "table1", "Table I"))
    clear = r.get("clear")
    if clear:
        md.append("### `table1-clear`: the same circle with no landmark within 2.5 m of the path"
                  "\n")
        md.append("The variant of docs/simulation.md that explains the FEJ-EKF's result above "
                  "(%d runs, paper's Table I in brackets):\n" % clear["runs"])
        md.append(metric_table(clear, "table1", ORDER))
        md.append(figures_md(rep, "table1-clear", "table1-clear"))


def section_table2(rep, md):
    md.append("## Table II: bearing-only SLAM, Monte Carlo\n")
    r = rep.data.get("table2")
    if not r or "error" in r:
        md.append("Not run.\n")
        return
    for key, title in (("plain", "the paper's stated parameters (`table2`)"),
                       ("low_noise", "turn rate measured to 1 % (`table2-low-noise`)")):
        res = r.get(key)
        if not res:
            continue
        md.append("### %s: %d runs, %d poses per run\n" % (title, res["runs"], res["poses"]))
        if res.get("blocks"):
            md.append(blocks_note(res) + "\n")
        md.append(metric_table(res, "table2", ORDER))
        md.append("")
    md.append("Information bound: on `table2` the Ideal-EKF's own covariance predicts a position "
              "sigma of %s m and a heading sigma of %s rad (`robot_position_sigma_m`, "
              "`robot_heading_sigma_rad`), against the paper's RMSE of 0.0427 m and 0.0045 rad "
              "for the same parameters: the paper's figures are below what its stated noise "
              "allows (docs/simulation.md). The low-noise variant has the paper's error sizes.\n"
              % (fmt(metric(r["plain"], "ideal-ekf", "robot_position_sigma_m"), 3),
                 fmt(metric(r["plain"], "ideal-ekf", "robot_heading_sigma_rad"), 3)))
    md.append(figures_md(rep, "table2", "Table II"))


def section_table3(rep, md):
    md.append("## Table III: indoor\n")
    r = rep.data.get("indoor") or {}
    md.append("### Simulated indoor run (the paper's 11-loop square, 63 corners, 20 KNOWN)\n")
    if r.get("vs_map"):
        m = r.get("map") or {}
        te = m.get("truth_error") or {}
        md.append("`ocslam-simulate --scenario indoor --seed %d --loops %d`, then `ocslam-map` "
                  "(the MAP reference: final cost %s, normalised chi2 %s; its own error against "
                  "the truth: position %s m, heading %s rad, landmarks %s m), then "
                  "`ocslam-replay` against the MAP (paper in brackets) and against the truth.\n"
                  % (SEED, rep.size("indoor_loops"), fmt(m.get("final_cost"), 6),
                     fmt(m.get("normalised_chi2"), 3), fmt(te.get("position_rmse_m"), 3),
                     fmt(te.get("heading_rmse_rad"), 3), fmt(te.get("landmark_rmse_m"), 3)))
        md.append("Against the MAP reference:\n")
        md.append(metric_table(r["vs_map"], "table3", ORDER, [CPU_ROW]))
        md.append("\nAgainst the truth:\n")
        md.append(metric_table(r["vs_truth"], "", ORDER))
        md.append("\nThe paper's CPU times (304-350 s) are for 23425 poses on a 2.53 GHz i5; "
                  "ocslam's for the run above on the machine of the provenance.\n")
        md.append(figures_md(rep, "indoor_vs_map", "indoor"))
    else:
        md.append("Not run.\n")
    section_indoor_mc(rep, md)
    md.append("### Real indoor data: MRCLAM against its MAP and against Vicon\n")
    m = rep.data.get("mrclam") or {}
    if "absent" in m:
        md.append("Not measurable here: %s.\n" % m["absent"])
        return
    md.append("`tools/table3.sh` (docs/datasets.md, \"Table III on MRCLAM\"): five surveyed "
              "landmarks as KNOWN, odometry calibrated leave-one-out, scored on the other "
              "landmarks%s. Mean over robots; paper in brackets.\n"
              % (", first %d poses, robot 1 only" % rep.size("mrclam_max_poses")
                 if rep.q else ""))
    for folder, robots in sorted((m.get("folders") or {}).items(), reverse=True):
        if not robots:
            md.append("%s: no robot ran.\n" % folder)
            continue
        for ref, title in (("vs_map", "against the MAP"), ("vs_vicon", "against Vicon")):
            rs = [rb[ref] for rb in robots.values() if rb.get(ref)]
            if not rs:
                continue
            names = [n for n in ORDER if any(n in by_name(x) for x in rs)]
            md.append("**%s, %d robot(s), %s**\n" % (folder, len(rs), title))
            lines = ["| | " + " | ".join(LABEL[n] for n in names) + " |",
                     "|---|" + "---|" * len(names)]
            for i, (key, label, digits) in enumerate(METRICS):
                cells = []
                for n in names:
                    v = mean_over(rs, n, key)
                    failed = sum(1 for x in rs if metric(x, n, key) is None)
                    cells.append(fmt(v, digits) + paper_metric_cell("table3", n, i) +
                                 (" [%d failed]" % failed if failed else ""))
                lines.append("| %s | %s |" % (label, " | ".join(cells)))
            lines.append("| Total CPU time, sum over robots | %s |" % " | ".join(
                secs(sum(cpu_of(x, n) or 0 for x in rs)) for n in names))
            md.append("\n".join(lines) + "\n")
        lines = ["| robot | poses | MAP converged | iterations | normalised chi2 | "
                 "position RMSE vs Vicon (m) | aligned (m) | heading (rad) |",
                 "|---|---|---|---|---|---|---|---|"]
        for rb, x in sorted(robots.items()):
            mp = x.get("map") or {}
            te = mp.get("truth_error") or {}
            lines.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
                rb, mp.get("poses", "-"), "yes" if mp.get("converged") else "no",
                mp.get("iterations", "-"), fmt(mp.get("normalised_chi2"), 3),
                fmt(te.get("position_rmse_m"), 3), fmt(te.get("aligned_position_rmse_m"), 3),
                fmt(te.get("heading_rmse_rad"), 3)))
        md.append("The MAP references' own error (%s):\n\n" % folder + "\n".join(lines) + "\n")
        md.append(mrclam_noise_table(folder, robots))
        if folder == "mrclam7":
            section_mrclam_ablation(m.get("ablation"), robots.get("1"), md)
        for rb in sorted(robots):
            md.append(figures_md(rep, "%s_r%s" % (folder, rb), "%s robot %s" % (folder, rb)))


def mrclam_noise_table(folder, robots):
    """The odometry scale and noise each robot's runs used (fitted leave-one-out from the other
    robots' Vicon, or the fixed defaults: docs/datasets.md)."""
    lines = ["| robot | odometry scale v, w | q_v (m²/s) | q_w (rad²/s) | σ_range (m) | "
             "σ_bearing (rad) | noise from |", "|---|---|---|---|---|---|---|"]
    for rb, x in sorted(robots.items()):
        res = x.get("vs_vicon") or x.get("vs_map") or {}
        sc, nz = res.get("mrclam_odometry_scale") or {}, res.get("mrclam_noise") or {}
        if not nz:
            continue
        src = nz.get("source", "-")
        if nz.get("robots"):
            src += " (robots %s)" % ", ".join(str(r) for r in nz["robots"])
        lines.append("| %s | %s, %s | %s | %s | %s | %s | %s |" % (
            rb, fmt(sc.get("v_scale"), 4), fmt(sc.get("w_scale"), 4), fmt(nz.get("q_v"), 3),
            fmt(nz.get("q_w"), 3), fmt(nz.get("sigma_range"), 3),
            fmt(nz.get("sigma_bearing"), 3), src))
    if len(lines) == 2:
        return ""
    return ("The calibration each robot's runs used (%s; a robot's own Vicon never sets its "
            "scale or noise):\n\n" % folder + "\n".join(lines) + "\n")


def section_mrclam_ablation(ab, table3_run, md):
    """mrclam7 robot 1 against Vicon: odometry as recorded, calibrated, and with KNOWN priors."""
    if not ab or not table3_run:
        return
    rec, plain = ab.get("recorded"), ab.get("plain_map") or {}
    auto = table3_run.get("vs_vicon")
    known = (table3_run.get("map") or {}).get("truth_error") or {}
    pe = plain.get("truth_error") or {}

    def filt(res, n):
        v = metric(res, n, "robot_position_rmse_m")
        return "-" if v is None else "%s (NEES %s)" % (fmt(v, 3), fmt(metric(
            res, n, "robot_pose_nees"), 3))

    fixed = ab.get("fixed_noise")
    lines = ["| mrclam7 robot 1 against Vicon | odometry as recorded, fixed noise | "
             "`--odometry-scale auto`, fixed noise | auto scale, leave-one-out noise (Table III) "
             "| the same + the KNOWN landmarks |", "|---|---|---|---|---|",
             "| MAP position RMSE, as solved (aligned) (m) | %s (%s) | - | - | %s (%s) |" % (
                 fmt(pe.get("position_rmse_m"), 3), fmt(pe.get("aligned_position_rmse_m"), 3),
                 fmt(known.get("position_rmse_m"), 3),
                 fmt(known.get("aligned_position_rmse_m"), 3))]
    for n in ("oc-ukf", "std-ekf", "std-ukf"):
        lines.append("| %s position RMSE (m) | %s | %s | %s | - |" % (
            LABEL[n], filt(rec, n), filt(fixed, n), filt(auto, n)))
    md.append("What the odometry calibration, the leave-one-out noise and the surveyed landmarks "
              "do (docs/datasets.md): the filters do not use KNOWN landmarks, so their column is "
              "the same with or without them.\n\n" + "\n".join(lines) + "\n")


def section_table4(rep, md):
    md.append("## Table IV: Victoria Park\n")
    v = rep.data.get("victoria") or {}
    lim = (" (first %d scans / poses)" % rep.size("vp_max_poses")) if rep.q else ""
    if v.get("raw"):
        res = v["raw"]
        names = [n for n in ORDER if n in by_name(res)]
        md.append("Raw log with ocslam's data association, against GPS%s: `ocslam-replay -i "
                  "victoria_park_raw`. The paper's RMSE against GPS (on the preprocessed log, "
                  "iSAM 1.6) in brackets.\n" % lim)
        lines = ["| | " + " | ".join(LABEL[n] for n in names) + " |",
                 "|---|" + "---|" * len(names)]
        lines.append("| Robot position RMSE vs GPS (m) | %s |" % " | ".join(
            (fmt(metric(res, n, "robot_position_rmse_m"), 3) if metric(
                res, n, "robot_position_rmse_m") is not None else "failed") +
            paper_cell("table4", n, 0) for n in names))
        lines.append("| Landmarks mapped | %s |" % " | ".join(
            str(by_name(res)[n].get("landmarks_mapped", "-")) for n in names))
        lines.append("| Total CPU time, association included | %s |" % " | ".join(
            secs(cpu_of(res, n)) for n in names))
        lines.append("| %s | %s |" % (PAPER_WAY_CPU_LABEL, " | ".join(
            paper_way_cpu(by_name(res)[n]) for n in names)))
        md.append("\n".join(lines) + "\n")
        md.append(figures_md(rep, "victoria_raw", "Victoria Park raw"))
    else:
        md.append("Raw log: not measurable here: %s.\n" % v.get("raw_absent", "failed"))
    if v.get("graph"):
        res = v["graph"]
        mp = v.get("graph_map") or {}
        md.append("The iSAM graph (6969 poses, the preprocessed log the paper's Table IV ran on, "
                  "with known correspondences) against its batch MAP%s (final cost %s, "
                  "normalised chi2 %s); the paper's total CPU times in brackets (it has no MAP "
                  "figures):\n" % (lim, fmt(mp.get("final_cost"), 6),
                                   fmt(mp.get("normalised_chi2"), 3)))
        md.append(metric_table(res, "", ORDER, [(
            "Total CPU time", lambda f: secs(f.get("cpu_time_s")) +
            paper_cell("table4", f["name"], 1)), (PAPER_WAY_CPU_LABEL, paper_way_cpu)]))
    else:
        md.append("Graph: not measurable here: %s.\n" % v.get("graph_absent", "failed"))


def section_cost(rep, md):
    md.append("## Cost: time per step against the state size\n")
    c = rep.data.get("cost") or {}
    if "scaling" not in c:
        md.append("Not measurable here: %s.\n" % c.get("absent", c.get("error", "failed")))
        return
    sc = c["scaling"]
    names = [n for n in ORDER if any(n in p["update_s"] for p in sc["points"])]
    md.append("`ocslam-perf --skip-victoria --skip-memory --landmarks %s`: thread CPU time per "
              "update and per propagation on synthetic states with M landmarks (n = 3 + 2M), "
              "median of %d rounds; the full-UKF within a %s budget "
              "(docs/performance.md).\n" % (rep.size("perf_landmarks"), sc["rounds"],
                                            secs(sc["full_ukf_budget_s"])))
    lines = ["| n | " + " | ".join(LABEL[n] for n in names) + " | Std-UKF / Std-EKF |",
             "|---|" + "---|" * (len(names) + 1)]
    for p in sc["points"]:
        u = p["update_s"]
        lines.append("| %d | %s | %s |" % (p["n"], " | ".join(
            usecs(u[n]) if n in u else "-" for n in names),
            ratio(u["std-ukf"] / u["std-ekf"])))
    lines.append("| exponent | %s | |" % " | ".join(
        "n^%.2f" % sc["exponents"][n]["update"] if n in sc["exponents"] else "-"
        for n in names))
    md.append("Per update:\n\n" + "\n".join(lines) + "\n")
    lines = ["| n | " + " | ".join(LABEL[n] for n in names) + " |",
             "|---|" + "---|" * len(names)]
    for p in sc["points"]:
        u = p["propagation_s"]
        lines.append("| %d | %s |" % (p["n"], " | ".join(usecs(u[n]) if n in u else "-"
                                                         for n in names)))
    lines.append("| exponent | %s |" % " | ".join(
        "n^%.2f" % sc["exponents"][n]["propagation"] if n in sc["exponents"] else "-"
        for n in names))
    md.append("Per propagation (the paper: linear for the constant-size UKF, cubic for the "
              "full-state UKF):\n\n" + "\n".join(lines) + "\n")
    md.append(figures_md(rep, "cost", "cost"))


def section_observability(rep, md):
    md.append("## Observability: the nullspace of each estimator's observability matrix\n")
    o = rep.data.get("observability") or {}
    if "rows" not in o:
        md.append("Not run.\n")
        return
    md.append("`ocslam-observability` on the Table I circle (%d loop(s), %s poses), at the last "
              "step; the nonlinear system has 3 unobservable directions (docs/observability.md)."
              "\n" % (rep.size("obs_loops"), o.get("poses")))
    lines = ["| estimator | nullspace dimension | angle to the true nullspace (rad) |",
             "|---|---|---|"]
    for row in o["rows"]:
        lines.append("| %s | %s | %s |" % (LABEL.get(row["estimator"], row["estimator"]),
                                           row["nullspace_dim"],
                                           fmt(row.get("angle_to_true_rad"), 2)))
    md.append("\n".join(lines) + "\n")




def section_indoor_mc(rep, md):
    """The indoor Monte Carlo behind C9, C11 and C12."""
    r = (rep.data.get("indoor") or {}).get("mc")
    if not r:
        return
    md.append("### Indoor Monte Carlo (the claims' evidence)\n")
    md.append("`ocslam-montecarlo --scenario indoor --runs %d --loops %d --seed %d -f %s`: %d "
              "poses per run, against the truth. C9, C11 and C12 are decided on these runs, "
              "paired run by run.\n" % (r["runs"], rep.size("indoor_mc_loops"), SEED,
                                        ",".join(f["name"] for f in r["filters"]), r["poses"]))
    md.append(metric_table(r, "", ORDER, [CPU_ROW]))
    md.append("")


def cell(text):
    """Text for a Markdown table cell: its pipes escaped."""
    return text.replace("|", "\\|")


def interval(lo, hi, digits=2):
    return "[%s, %s]" % (fmt(lo, digits), fmt(hi, digits))


def comparison_row(cid, c):
    if c.get("kind") == "ratio":
        row = "| %s | %s / %s | CPU ratio | %d | - | median %s [%s, %s], range %s-%s | - | - "
        return (row + "| within 1/%s-%s | %s |") % (
            cid, LABEL.get(c["a"], c["a"]), LABEL.get(c["b"], c["b"]), c["n"],
            ratio(c["median"]), ratio(c["ci_low"]), ratio(c["ci_high"]), ratio(c["min"]),
            ratio(c["max"]), ratio(c["threshold"]), ratio(c["threshold"]), c["side"])
    fails = " (failed %d / %d)" % (c["failed_a"], c["failed_b"]) if (
        c["failed_a"] or c["failed_b"]) else ""
    margin = " (margin ±%s)" % fmt(c["margin"], 3) if c.get("margin") else ""
    return "| %s | %s vs %s | %s | %d | %d / %d / %d%s | %s %s%s | %s | %s | %s | %s |" % (
        cid, LABEL.get(c["a"], c["a"]), LABEL.get(c["b"], c["b"]), cell(c["metric"]), c["n"],
        c["wins"], c["losses"], c["ties"], fails, fmt(c["estimate"], 3),
        interval(c["holm_low"], c["holm_high"], 3), margin, fmt(c["sign_p"], 3),
        fmt(c["wilcoxon_p"], 3), "%.4g" % c["level"], c["side"])


def section_claims(claims, md, quick):
    md.append("## The paper's claims\n")
    md.append(
        "Each verdict is computed by the rule beside it, stated before the numbers "
        "(docs/report.md, \"The claims and their rules\"): accuracy and consistency are "
        "compared run by run (paired: the Monte-Carlo runs share their data), with the "
        "Hodges-Lehmann estimate of the per-run difference and its distribution-free interval, "
        "Holm-corrected over the claim's comparisons. **holds**: every comparison's interval on "
        "the claimed side; **does not hold**: one on the other side; **undecided**: otherwise. "
        "Table I and Table II claims pool %d seed blocks (seeds %s) and show each block's "
        "verdict; a claim whose blocks disagree is flagged *seed-sensitive*.%s\n" % (
            len(SEED_BLOCKS), ", ".join(str(s) for s in SEED_BLOCKS),
            " This quick report's blocks are small: its verdicts are weaker than the full "
            "report's." if quick else ""))
    for group, title in ((claims_mod.GROUP_PAPER, None),
                         (claims_mod.GROUP_ISAM, "### The iSAM claims against isam-like\n\n"
                          "C5, C11, C13b and C14 above are decided against isam-1.6, iSAM 1.6 "
                          "with the paper's standard parameters. ocslam's own smoother, "
                          "isam-like, removes the mechanism the paper blames for iSAM's errors "
                          "(stale rows between batch steps: docs/estimators.md, \"The two "
                          "smoothers side by side\"); the same rules against it, not counted "
                          "above:\n")):
        mine = [c for c in claims if c["group"] == group]
        if title:
            md.append(title)
        lines = ["| | claim | paper | rule | measured | blocks | verdict |",
                 "|---|---|---|---|---|---|---|"]
        for c in mine:
            blocks = ", ".join("%s: %s" % (b["seed"], b["verdict"]) for b in c["blocks"]) or "-"
            if c["seed_sensitive"]:
                blocks += " (*seed-sensitive*)"
            lines.append("| %s | %s | %s | %s | %s | %s | **%s** |" % (
                c["id"], cell(c["claim"]), c["section"], cell(c["rule"]), cell(c["evidence"]),
                blocks, c["verdict"]))
        md.append("\n".join(lines) + "\n")
        counts, total = claims_mod.tally(claims, group)
        md.append("%d claims: %s.\n" % (total, ", ".join(
            "%d %s" % (counts[v], v) for v in claims_mod.VERDICTS if counts[v] or v in (
                claims_mod.HOLDS, claims_mod.FAILS, claims_mod.UNDECIDED))))
    rows = ["| claim | comparison | metric | n | wins / losses / ties | estimate [Holm interval] "
            "| sign p | Wilcoxon p | Holm level | interval on |", "|---|---|---|---|---|---|---|"
            "---|---|---|"]
    for c in claims:
        for comp in c.get("comparisons", []):
            rows.append(comparison_row(c["id"], decoded(comp)))
    md.append("### Every comparison\n")
    md.append("d = m(B) - m(A) per run, positive where A (the first) did better; a run where one "
              "estimator failed is a loss for it. The estimate is the Hodges-Lehmann median of "
              "the Walsh averages, the interval its distribution-free interval at the Holm "
              "level; p-values are two-sided (docs/statistics.md).\n")
    md.append("\n".join(rows) + "\n")
    notes = [(c["id"], NOTES[c["id"]]) for c in claims
             if c["verdict"] in (claims_mod.FAILS, claims_mod.UNDECIDED) and c["id"] in NOTES]
    if notes:
        md.append("What is known about the claims that do not hold or stay undecided (context, "
                  "not part of the verdict):\n\n" + "\n".join(
                      "* %s: %s" % (cid, note) for cid, note in notes) + "\n")


def decoded(comp):
    """A comparison record with the "inf" strings of report.json back as floats."""
    return {k: (float(v) if v in ("inf", "-inf") else v) for k, v in comp.items()}


# What is known about a claim that does not hold or is undecided: printed under the claim
# table (context for the reader, not part of the verdict).
NOTES = {
    "C5": "iSAM 1.6's column is ocslam's isam-1.6: iSAM 1.6's schedule and stale rows on "
          "ocslam's factor graph, with iSAM's pose-0 prior (docs/estimators.md, \"iSAM 1.6 "
          "(isam-1.6)\"; measured beside isam-like: docs/results/isam-1.6.md).",
    "C5 (isam-like)": "isam-like is not iSAM 1.6: at each batch step it relinearises every "
                      "factor and iterates to the batch MAP, and between batch steps it updates "
                      "its marginal at the current estimate (docs/results/isam-like.md), which "
                      "removes the stale rows the paper blames for iSAM's larger errors.",
    "C6": "at the paper's stated noise the heading random walk dominates every filter's error "
          "(docs/simulation.md, \"The information bound\"); the low-noise variant's verdict is "
          "given beside it.",
    "C3": "the OC-UKF and the OC-EKF share their observability constraint (docs/oc-ekf.md), so "
          "they differ only in the linearisation of each step: their per-run RMSEs differ by far "
          "less than the runs differ from each other, and the comparison rows show on which "
          "metric the data decide.",
    "C7": "as C3, and at the paper's stated noise the heading random walk dominates every "
          "filter's error (docs/simulation.md, \"The information bound\"); the low-noise "
          "variant's verdict is given beside it.",
    "C8": "see C7.",
    "C9": "the simulated indoor scenario has little sensor noise (docs/simulation.md, "
          "\"IndoorScenario\"): linearisation errors are small and the filters' errors are close "
          "to each other; the real-data test of the claim is C10.",
    "C10": "the MRCLAM odometry is commanded velocity, calibrated leave-one-out "
           "(docs/datasets.md); recordings where an estimator failed its health checks are left "
           "out of its comparisons and listed.",
    "C11": "see C5.",
    "C11 (isam-like)": "see C5 (isam-like).",
    "C12": "ocslam's EKFs and UKFs share one update path and cost the same order, but the UKF "
           "does more work per step by a constant factor (docs/performance.md); the paper's "
           "timings (1.006 and 1.012) were dominated by what both filters share.",
    "C13": "one recording cannot decide a comparison; ocslam replays the raw log with its own "
           "data association against GPS (docs/association.md).",
    "C13b": "see C13.",
    "C13b (isam-like)": "see C13.",
    "C14": "ocslam's filters are far faster than the paper's timings, while iSAM 1.6's batch "
           "steps (a relinearisation and a Cholesky of every factor every 100 steps) and its "
           "Givens rows and back substitutions cost far more per step than an EKF update "
           "(docs/results/isam-1.6.md).",
    "C14 (isam-like)": "ocslam's filters are far faster than the paper's timings while its "
                       "smoother does far more work per step than an EKF (docs/performance.md).",
}


def write_report(rep, wall_s):
    claims = claims_mod.evaluate_claims(rep.data)
    md = ["# ocslam reproduces Huang, Mourikis, Roumeliotis: the report\n",
          "Written by `tools/ocslam-report%s` (docs/report.md). Every figure below was computed "
          "by the ocslam apps in this run; the paper's are in brackets. %s\n" % (
              " --quick" if rep.q else "",
              "This is the **quick** report: fewer runs, loops and poses than the paper's "
              "studies, so its figures are not the paper's conditions." if rep.q else
              "The studies have the paper's sizes.")]
    if rep.runner.failures:
        md.append("**Failures:**\n\n" + "\n".join("* " + f for f in rep.runner.failures) + "\n")
    md.append(provenance(rep, wall_s))
    section_claims(claims, md, rep.q)
    for fn in (section_table1, section_table2, section_table3, section_table4, section_cost,
               section_observability):
        fn(rep, md)
        md.append("")
    text = "\n".join(md).rstrip() + "\n"
    with open(rep.path("README.md"), "w") as f:
        f.write(text)
    counts, total = claims_mod.tally(claims)
    summary = {"quick": rep.q, "wall_s": wall_s, "source": source_trees(),
               "seed_blocks": SEED_BLOCKS, "tally": dict(counts, claims=total),
               "claims": claims, "failures": rep.runner.failures,
               "dataset_checksums": [{"dataset": d, "file": f, "sha256": h, "check": ok}
                                     for d, f, h, ok in getattr(rep, "checksums", [])],
               "studies": [{"name": n, "wall_s": w, "cpu_s": c, "status": s}
                           for n, w, c, s in rep.runner.studies]}
    with open(rep.path("report.json"), "w") as f:
        json.dump(summary, f, indent=2)
        f.write("\n")
    open(rep.path(MARKER), "w").close()
    return claims
