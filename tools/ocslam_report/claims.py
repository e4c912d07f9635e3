"""The paper's claims: one line of the paper each, a rule fixed before the numbers, a
three-valued verdict (docs/report.md, "The claims and their rules").

Three kinds of rule:

* accuracy: paired per-run robot position RMSE, A against B run by run;
* consistency: paired per-run distance from consistency |ln(NEES_i / 3)| (3 = the pose's
  dimension; never "lower NEES is better"), or from the Ideal-EKF's NEES of the same run where
  the claim is about the Ideal-EKF;
* cost: the per-repetition CPU ratio, its median with a distribution-free 95 % interval and its
  range, against a threshold taken from the paper's own wording.

A claim makes one or more comparisons, each set up so that a positive difference supports the
claim. It holds when every comparison's interval lies on the claimed side (Holm-corrected over
the claim's comparisons), does not hold when one lies on the other side, and is undecided
otherwise. The observability claims are structural (a rank) and need no statistics.
"""

import math

from . import stats
from .formatting import fmt, ratio
from .names import (ASSOCIATION_CPU, COUNTERS, COVARIANCE_CPU, CPU, FAILED, FAILURE, ISAM,
                    ISAM_LIKE, LABEL, PER_RUN, POSE_DIM, POSE_NEES, POSITION_RMSE)
from .runner import by_name

HOLDS, FAILS, UNDECIDED = "holds", "does not hold", "undecided"
NOT_MEASURABLE, NOT_TESTABLE = "not measurable here", "not testable here"
VERDICTS = (HOLDS, FAILS, UNDECIDED, NOT_TESTABLE, NOT_MEASURABLE)
ALPHA = 0.05
# A ratio within 10 % is what the paper calls comparable: Table IV's OC-UKF and iSAM times
# (34.6 s and 31.5 s, ratio 1.10) are "comparable", Table III's filters (304-308 s) "about the
# same". C12 and C14 use this threshold.
COMPARABLE_RATIO = 1.10
# A cost claim needs at least this many repetitions: the fewest whose range is a 95 % interval
# of the median (1 - 2 / 2^6 = 0.97; five give 0.94).
MIN_REPETITIONS = 6
# C8's equivalence margin: within 10 %, as a log ratio.
EQUIVALENCE_MARGIN = math.log(1.10)

# The groups of claims: the paper's claims make the tally, the iSAM claims (C5, C11, C13b, C14)
# among them decided against isam-1.6, iSAM 1.6 as the paper ran it; the same rules against
# ocslam's own smoother (isam-like), which removes the mechanism the paper blames for iSAM's
# errors, are reported apart ("C5 (isam-like)", ...) and not counted.
GROUP_PAPER, GROUP_ISAM = "paper", "isam-like"


def isam_like_id(cid):
    """The id of an iSAM claim's row for isam-like, beside the claim itself."""
    return "%s (%s)" % (cid, ISAM_LIKE)


class Missing(LookupError):
    """A figure a rule needs was not measured: the claim is not measurable here."""


# ---------------------------------------------------------------------------------------------
# Per-run data.

def runs_of(result, name):
    """The per-run records of estimator `name` in a Monte-Carlo result (Missing without)."""
    f = by_name(result).get(name)
    if f is None or PER_RUN not in f:
        raise Missing("%s has no per-run records" % LABEL.get(name, name))
    return f[PER_RUN]


def nees_distance(nees, reference=POSE_DIM):
    """|ln(NEES / reference)|: 0 for a filter whose NEES is what it should be."""
    if nees is None or reference is None or nees <= 0 or reference <= 0:
        return None
    return abs(math.log(nees / reference))


def per_run(blocks, name, value):
    """(values, failed) of estimator `name` over the pooled runs of `blocks` (each block's runs
    in run order, blocks in order). value(record, run_index, block) gives the metric, None when
    it cannot be formed (counted as failed)."""
    vals, failed = [], []
    for block in blocks:
        for i, rec in enumerate(runs_of(block, name)):
            v = None if rec.get(FAILED) else value(rec, i, block)
            vals.append(0.0 if v is None else v)
            failed.append(v is None)
    return vals, failed


def metric_value(key):
    return lambda rec, _i, _block: rec.get(key)


def consistency_value(reference=None):
    """|ln(NEES_i / 3)|, or |ln(NEES_i / NEES_i of `reference`)| with a reference estimator."""
    if reference is None:
        return lambda rec, _i, _block: nees_distance(rec.get(POSE_NEES))

    def value(rec, i, block):
        ref = runs_of(block, reference)[i]
        return None if ref.get(FAILED) else nees_distance(rec.get(POSE_NEES), ref.get(POSE_NEES))
    return value


def gain_value(rec, _i, _block):
    """|ln(NEES/3)| - ln RMSE: for A against B, m(B) - m(A) is A's consistency gain minus its
    accuracy gain, both in natural-log units (C4)."""
    dist, rmse = nees_distance(rec.get(POSE_NEES)), rec.get(POSITION_RMSE)
    return None if dist is None or not rmse or rmse <= 0 else dist - math.log(rmse)


METRIC_NAMES = {"rmse": "position RMSE (m)", "consistency": "|ln(NEES/3)|",
                "to_ideal": "|ln(NEES/NEES of Ideal-EKF)|",
                "gain": "consistency gain - accuracy gain (log)"}


def with_differences(d, failed_a, failed_b, a, b, metric):
    """The record for differences d (positive: a better), keeping them ("d") for decide()."""
    c = stats.compare_differences(d, failed_a, failed_b, name_a=a, name_b=b, metric=metric)
    c["d"] = d
    return c


def paired(blocks, a, b, kind):
    """The paired comparison of a against b over `blocks` for a kind of metric; positive
    differences mean a did better."""
    value = {"rmse": metric_value(POSITION_RMSE), "consistency": consistency_value(),
             "to_ideal": consistency_value("ideal-ekf"), "gain": gain_value}[kind]
    va, fa = per_run(blocks, a, value)
    vb, fb = per_run(blocks, b, value)
    return with_differences(stats.differences(va, vb, fa, fb), sum(fa), sum(fb), a, b,
                            METRIC_NAMES[kind])


# ---------------------------------------------------------------------------------------------
# From comparisons to a verdict.

def decide(comparisons, alpha=ALPHA):
    """Holm over the claim's comparisons: each paired comparison's interval at its Holm level
    (from its differences "d", which it drops). Adds `level`, `holm_low`, `holm_high` and
    `side` to every comparison; returns the claim's verdict."""
    tested = [c for c in comparisons if c.get("kind", "paired") == "paired"]
    levels = stats.holm_levels([c["wilcoxon_p"] for c in tested], alpha)
    for c, level in zip(tested, levels):
        c["level"] = level
        _, lo, hi = stats.hodges_lehmann(c.pop("d"), 1.0 - level)
        c["holm_low"], c["holm_high"] = lo, hi
        margin = c.get("margin")
        if margin is None:  # superiority: the claimed side is d > 0
            c["side"] = "claimed" if lo > 0 else "other" if hi < 0 else "neither"
        else:  # equivalence: |d| < margin
            c["side"] = ("claimed" if -margin < lo and hi < margin else
                         "other" if lo >= margin or hi <= -margin else "neither")
    for c in comparisons:
        if c.get("kind") == "ratio":  # comparable: inside [1/T, T]
            t = c["threshold"]
            c["side"] = ("claimed" if 1 / t <= c["ci_low"] and c["ci_high"] <= t else
                         "other" if c["ci_low"] > t or c["ci_high"] < 1 / t else "neither")
    if any(c["side"] == "other" for c in comparisons):
        return FAILS
    if comparisons and all(c["side"] == "claimed" for c in comparisons):
        return HOLDS
    return UNDECIDED


def superiority(blocks, a, bs, kinds):
    """a better than every one of bs in every kind of metric: the comparisons."""
    out = []
    for kind in kinds:
        for b in bs:
            out.append(paired(blocks, a, b, kind))
    return out


def describe(c):
    """One comparison, as the claim table's evidence shows it (the comparison table has the
    rest: ties, failures, both p-values, the Holm level)."""
    if c.get("kind") == "ratio":
        return "%s/%s CPU ratio: median %s [%s, %s] over %d repetitions (range %s-%s)" % (
            LABEL.get(c["a"], c["a"]), LABEL.get(c["b"], c["b"]), ratio(c["median"]),
            ratio(c["ci_low"]), ratio(c["ci_high"]), c["n"], ratio(c["min"]), ratio(c["max"]))
    if c.get("margin") is not None:  # equivalence: B against A within the margin
        return "%s against %s, %s: HL %s [%s, %s] (margin ±%s), p %s" % (
            LABEL.get(c["b"], c["b"]), LABEL.get(c["a"], c["a"]), c["metric"],
            fmt(c["estimate"], 2), fmt(c.get("holm_low", c["ci_low"]), 2),
            fmt(c.get("holm_high", c["ci_high"]), 2), fmt(c["margin"], 2),
            fmt(c["wilcoxon_p"], 2))
    return "%s vs %s, %s: %d/%d better, HL %s [%s, %s], p %s" % (
        LABEL.get(c["a"], c["a"]), LABEL.get(c["b"], c["b"]), c["metric"], c["wins"], c["n"],
        fmt(c["estimate"], 2), fmt(c.get("holm_low", c["ci_low"]), 2),
        fmt(c.get("holm_high", c["ci_high"]), 2), fmt(c["wilcoxon_p"], 2))


# ---------------------------------------------------------------------------------------------
# The claims.

class Claim:
    def __init__(self, cid, section, text, rule, group, source, fn):
        self.cid, self.section, self.text, self.rule = cid, section, text, rule
        self.group, self.source, self.fn = group, source, fn


def blocks_of(key, sub=None):
    """The seed blocks of a Monte-Carlo study of the report (Missing if it did not run)."""
    def get(d):
        r = d.get(key)
        if sub:
            r = (r or {}).get(sub)
        if not r or "error" in r:
            raise Missing("the %s study did not run" % key)
        return r.get("blocks") or [r]
    return get


def single(key, sub):
    def get(d):
        r = (d.get(key) or {}).get(sub)
        if not r or "error" in r:
            raise Missing("the %s study did not run" % key)
        return [r]
    return get


def nothing(_d):
    return None


def rule_superior(a, bs, kinds):
    return lambda blocks: superiority(blocks, a, bs, kinds)


def rule_both_superior(names, other, kinds):
    def fn(blocks):
        out = []
        for n in names:
            out += superiority(blocks, n, [other], kinds)
        return out
    return fn


def rule_gain_nees_over_rmse(blocks):
    """C4: per run, the OC-UKF's consistency gain over the OC-EKF, |ln(N_E/3)| - |ln(N_U/3)|,
    exceeds its accuracy gain ln(R_E / R_U) (both natural-log units)."""
    return [paired(blocks, "oc-ukf", "oc-ekf", "gain")]


def rule_equivalent(a, b):
    """C8: a within 10 % of b, run by run: ln(RMSE_a / RMSE_b) and the difference of the
    distances from consistency, each with its interval inside (-ln 1.1, ln 1.1)."""
    def fn(blocks):
        out = []
        for kind, key in (("log RMSE ratio", POSITION_RMSE), ("|ln(NEES/3)| difference", None)):
            d, fa, fb = [], 0, 0
            for block in blocks:
                for x, y in zip(runs_of(block, a), runs_of(block, b)):
                    if x.get(FAILED) or y.get(FAILED):
                        fa += bool(x.get(FAILED))
                        fb += bool(y.get(FAILED))
                        d.append(math.inf)  # a failure is never equivalent
                        continue
                    if key:
                        d.append(math.log(x[key] / y[key]))
                    else:
                        d.append(nees_distance(x.get(POSE_NEES)) - nees_distance(y.get(POSE_NEES)))
            c = with_differences(d, fa, fb, b, a, kind)
            c["margin"] = EQUIVALENCE_MARGIN
            out.append(c)
        return out
    return fn


def ratio_record(a, b, ratios):
    lo, hi = stats.median_interval(ratios)
    return {"kind": "ratio", "a": a, "b": b, "n": len(ratios), "median": stats.median(ratios),
            "min": min(ratios), "max": max(ratios), "ci_low": lo, "ci_high": hi,
            "threshold": COMPARABLE_RATIO}


def rule_cpu_ratio(pairs):
    """Cost: for each (a, b), the per-run CPU ratio a/b over the Monte-Carlo runs."""
    def fn(blocks):
        out = []
        for a, b in pairs:
            rs = []
            for block in blocks:
                for x, y in zip(runs_of(block, a), runs_of(block, b)):
                    if x.get(FAILED) or y.get(FAILED):
                        continue
                    if x.get(CPU) is None or not y.get(CPU):
                        raise Missing("the per-run CPU times were not recorded")
                    rs.append(x[CPU] / y[CPU])
            if len(rs) < MIN_REPETITIONS:
                raise Missing("fewer than %d repetitions with CPU times" % MIN_REPETITIONS)
            out.append(ratio_record(a, b, rs))
        return out
    return fn


def replay_pairs(results, a, b, key):
    """Paired values of a and b over replay results (one per recording and robot), only where
    both produced a scored run; and the recordings where one failed."""
    va, vb, failures = [], [], []
    for tag, res in results:
        fa, fb = by_name(res).get(a), by_name(res).get(b)
        if fa is None or fb is None:
            continue
        bad = [n for n, f in ((a, fa), (b, fb)) if f.get(FAILURE) or f.get(key) is None]
        if bad:
            failures.append("%s: %s failed" % (tag, ", ".join(LABEL.get(n, n) for n in bad)))
            continue
        va.append(fa[key])
        vb.append(fb[key])
    return va, vb, failures


def rule_replay_superior(a, bs, key=POSITION_RMSE):
    """Accuracy over a set of replays (recordings, robots), where both scored."""
    def fn(results):
        out = []
        for b in bs:
            va, vb, failures = replay_pairs(results, a, b, key)
            c = with_differences([y - x for x, y in zip(va, vb)], 0, 0, a, b,
                                 METRIC_NAMES["rmse"])
            c["excluded"] = failures
            out.append(c)
        return out
    return fn


def mrclam_results(d, ref="vs_vicon"):
    m = d.get("mrclam") or {}
    if "absent" in m:
        raise Missing(m["absent"])
    out = []
    for folder, robots in sorted((m.get("folders") or {}).items()):
        out += [("%s robot %s" % (folder, rb), r[ref]) for rb, r in sorted(robots.items())
                if r.get(ref)]
    if not out:
        raise Missing("no MRCLAM run with Vicon (dataset absent or failed)")
    return out


def victoria(sub):
    def get(d):
        v = d.get("victoria") or {}
        if not v.get(sub):
            raise Missing(v.get(sub + "_absent", "the Victoria Park study did not run"))
        return [("victoria_park_raw" if sub == "raw" else "victoria_park", v[sub])]
    return get


def cpu_without_covariances(f):
    """An estimator's CPU time the way the paper timed iSAM: without its marginal covariances
    (and the data association), from its counters (docs/outputs.md); None without them."""
    c = f.get(COUNTERS) or {}
    if f.get(CPU) is None or c.get(COVARIANCE_CPU) is None:
        return None
    return f[CPU] - c[COVARIANCE_CPU] - c.get(ASSOCIATION_CPU, 0.0)


def vp_cpu(name, paper_way=False):
    """C14's ratios over the graph's repetitions: the OC-UKF's total CPU over `name`'s, total
    or (paper_way) without its marginal covariances."""
    def get(d):
        v = d.get("victoria") or {}
        reps = v.get("graph_cpu_repeats")
        if not reps:
            raise Missing(v.get("graph_absent", "the Victoria Park graph did not run"))
        rs = []
        for r in reps:
            a, b = by_name(r).get("oc-ukf"), by_name(r).get(name)
            if not a or not b or not a.get(CPU):
                continue
            t = cpu_without_covariances(b) if paper_way else b.get(CPU)
            if t:
                rs.append(a[CPU] / t)
        if len(rs) < MIN_REPETITIONS:
            raise Missing("fewer than %d repetitions of the graph replay with %s" % (
                MIN_REPETITIONS, LABEL.get(name, name)))
        return [ratio_record("oc-ukf", name, rs)]
    return get


# The deterministic claims (cost exponents, observability ranks): two-valued.

def cost_points(d):
    c = d.get("cost") or {}
    if "absent" in c or "scaling" not in c:
        raise Missing(c.get("absent", "the cost study did not run"))
    return c["scaling"]


def loglog_slope(xs, ys):
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    sxx = sum((a - mx) ** 2 for a in lx)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sxx


def c_ukf_quadratic(d):
    sc = cost_points(d)
    ex = sc["exponents"]
    last = sc["points"][-1]
    if ex.get("std-ukf") is None or ex.get("oc-ukf") is None:
        raise Missing("no fitted exponent")
    e1, e2 = ex["std-ukf"]["update"], ex["oc-ukf"]["update"]
    r1 = last["update_s"]["std-ukf"] / last["update_s"]["std-ekf"]
    r2 = last["update_s"]["oc-ukf"] / last["update_s"]["std-ekf"]
    e0 = ex["std-ekf"]["update"]
    ok = all(abs(e - e0) <= 0.3 and e < 2.5 for e in (e1, e2)) and r1 <= 2 and r2 <= 2
    return (HOLDS if ok else FAILS), (
        "update time ∝ n^%.2f (Std-UKF), n^%.2f (OC-UKF), n^%.2f (Std-EKF); at n = %d: "
        "Std-UKF/Std-EKF %s, OC-UKF/Std-EKF %s" % (e1, e2, e0, last["n"], ratio(r1), ratio(r2)))


def c_full_cubic(d):
    sc = cost_points(d)
    pts = [p for p in sc["points"] if "full-ukf" in p["update_s"]]
    if len(pts) < 2:
        return NOT_MEASURABLE, "the full-UKF's time budget reached fewer than two state sizes"
    xs = [p["n"] for p in pts]
    ys = [p["update_s"]["full-ukf"] + p["propagation_s"]["full-ukf"] for p in pts]
    e = loglog_slope(xs, ys)
    return (HOLDS if e >= 2.5 else FAILS), "full-UKF time per step ∝ n^%.2f over n = %s" % (
        e, ", ".join(str(x) for x in xs))


def nullspace(d):
    o = d.get("observability") or {}
    if "rows" not in o:
        raise Missing("the observability study did not run")
    return {row["estimator"]: row["nullspace_dim"] for row in o["rows"]
            if row.get("failure") is None}


def c_nullspace(names, ok_fn):
    def fn(d):
        dims = nullspace(d)
        if any(dims.get(n) is None for n in names):
            raise Missing("a nullspace was not computed")
        return (HOLDS if all(ok_fn(dims[n]) for n in names) else FAILS), ", ".join(
            "%s %d" % (LABEL[n], dims[n]) for n in names)
    return fn


def c_ekf_nullspace(d):
    dims = nullspace(d)
    if dims.get("std-ekf") is None or dims.get("oc-ekf") is None:
        raise Missing("a nullspace was not computed")
    ok = dims["std-ekf"] < 3 and dims["oc-ekf"] == 3
    return (HOLDS if ok else FAILS), "Std-EKF %d, OC-EKF %d" % (dims["std-ekf"], dims["oc-ekf"])


RMSE, CONS = ("rmse",), ("consistency",)
BOTH = ("rmse", "consistency")
T1, T2 = blocks_of("table1"), blocks_of("table2", "plain")
INDOOR = single("indoor", "mc")


# The iSAM claims' lines of the paper (each decided against isam-1.6, and again against
# isam-like beside it).
C5_TEXT = "The OC-EKF and the OC-UKF are slightly more accurate and consistent than iSAM."
C11_TEXT = "Indoors, the OC-EKF and the OC-UKF are more consistent than iSAM."
C13B_TEXT = "On Victoria Park the OC-UKF is more accurate than iSAM."
C14_TEXT = "On Victoria Park the OC-UKF's CPU time is comparable to iSAM's (within about 10 %)."


def claim_list():
    C = []

    def add(*a):
        C.append(Claim(*a))

    add("C1", "VII-A, Table I", "The OC-UKF's robot-pose NEES is the closest to the Ideal-EKF's "
        "(range-bearing).", "consistency: per-run |ln(NEES / NEES of the Ideal-EKF in the same "
        "run)| of the OC-UKF below the Std-EKF's, OC-EKF's and Std-UKF's", GROUP_PAPER, T1,
        rule_superior("oc-ukf", ["std-ekf", "oc-ekf", "std-ukf"], ("to_ideal",)))
    add("C2", "VII-A, Table I", "The OC-UKF is more accurate and more consistent than the "
        "Std-EKF and the Std-UKF (range-bearing).", "accuracy and consistency: per-run position "
        "RMSE and |ln(NEES/3)| of the OC-UKF below both", GROUP_PAPER, T1,
        rule_superior("oc-ukf", ["std-ekf", "std-ukf"], BOTH))
    add("C3", "VII-A, Table I", "The OC-UKF outperforms the OC-EKF in RMSE and NEES "
        "(range-bearing).", "accuracy and consistency: per-run position RMSE and |ln(NEES/3)| "
        "of the OC-UKF below the OC-EKF's", GROUP_PAPER, T1,
        rule_superior("oc-ukf", ["oc-ekf"], BOTH))
    add("C4", "VII-A", "The OC-UKF's advantage over the OC-EKF is larger in NEES than in RMSE.",
        "per run, the OC-UKF's consistency gain |ln(N_OC-EKF/3)| - |ln(N_OC-UKF/3)| above its "
        "accuracy gain ln(RMSE_OC-EKF / RMSE_OC-UKF)", GROUP_PAPER, T1,
        rule_gain_nees_over_rmse)
    add("C5", "VII-A, Table I", C5_TEXT, "accuracy and consistency: per-run position RMSE and "
        "|ln(NEES/3)| of both below iSAM 1.6's", GROUP_PAPER, T1,
        rule_both_superior(["oc-ekf", "oc-ukf"], ISAM, BOTH))
    add("C6", "VII-B, Table II", "In bearing-only SLAM the Std-UKF is more accurate and more "
        "consistent than the Std-EKF.", "accuracy and consistency: per-run position RMSE and "
        "|ln(NEES/3)| of the Std-UKF below the Std-EKF's (table2)", GROUP_PAPER, T2,
        rule_superior("std-ukf", ["std-ekf"], BOTH))
    add("C7", "VII-B, Table II", "In bearing-only SLAM the OC-UKF is more accurate and more "
        "consistent than the OC-EKF.", "accuracy and consistency: per-run position RMSE and "
        "|ln(NEES/3)| of the OC-UKF below the OC-EKF's (table2)", GROUP_PAPER, T2,
        rule_superior("oc-ukf", ["oc-ekf"], BOTH))
    add("C8", "VII-B", "In bearing-only SLAM the OC-UKF performs comparably to the Ideal-EKF.",
        "equivalence: per-run ln(RMSE_OC-UKF / RMSE_Ideal-EKF) and the difference of "
        "|ln(NEES/3)| both within ±ln 1.1 (table2)", GROUP_PAPER, T2,
        rule_equivalent("oc-ukf", "ideal-ekf"))
    add("C9", "VIII-A, Table III", "Indoors, the OC-UKF is more accurate than the Std-EKF, the "
        "Std-UKF and the OC-EKF.", "accuracy: per-run position RMSE against the truth, indoor "
        "Monte Carlo, of the OC-UKF below the three", GROUP_PAPER, INDOOR,
        rule_superior("oc-ukf", ["std-ekf", "std-ukf", "oc-ekf"], RMSE))
    add("C10", "VIII-A, Table III", "On real indoor data, the OC-UKF is more accurate than the "
        "Std-EKF, the Std-UKF and the OC-EKF.", "accuracy: position RMSE against Vicon, paired "
        "by MRCLAM robot where both scored, of the OC-UKF below the three", GROUP_PAPER,
        mrclam_results, rule_replay_superior("oc-ukf", ["std-ekf", "std-ukf", "oc-ekf"]))
    add("C11", "VIII-A, Table III", C11_TEXT, "consistency: per-run |ln(NEES/3)| against the "
        "truth, indoor Monte Carlo, of both below iSAM 1.6's", GROUP_PAPER, INDOOR,
        rule_both_superior(["oc-ekf", "oc-ukf"], ISAM, CONS))
    add("C12", "VIII-A, Lemma IV.1", "The two UKFs take about the same CPU time as the two "
        "EKFs.", "cost: per-run CPU ratios Std-UKF/Std-EKF and OC-UKF/OC-EKF, indoor Monte "
        "Carlo: 95 %% interval of the median within [1/%.2f, %.2f] (the paper's \"comparable\")"
        % (COMPARABLE_RATIO, COMPARABLE_RATIO), GROUP_PAPER, INDOOR,
        rule_cpu_ratio([("std-ukf", "std-ekf"), ("oc-ukf", "oc-ekf")]))
    add("C13", "VIII-B, Table IV", "On Victoria Park the OC-UKF is more accurate than the "
        "OC-EKF.", "accuracy: position RMSE against GPS on the raw log with ocslam's "
        "association, the OC-UKF below the OC-EKF (one recording)", GROUP_PAPER,
        victoria("raw"), rule_replay_superior("oc-ukf", ["oc-ekf"]))
    add("C13b", "VIII-B, Table IV", C13B_TEXT, "accuracy: position RMSE against GPS on the raw "
        "log, the OC-UKF below iSAM 1.6's (one recording)", GROUP_PAPER, victoria("raw"),
        rule_replay_superior("oc-ukf", [ISAM]))
    add("C14", "VIII-B, Table IV", C14_TEXT, "cost: the OC-UKF's total CPU over iSAM 1.6's "
        "without its marginal covariances (the paper's timing of iSAM) on the graph over 6 "
        "repetitions, 95 %% interval of the median within [1/%.2f, %.2f]" % (
            COMPARABLE_RATIO, COMPARABLE_RATIO), GROUP_PAPER, vp_cpu(ISAM, paper_way=True), None)
    add("C15", "IV, Lemma IV.1", "With the constant-size sampling the UKF update costs "
        "O(n^2), the same order as the EKF's.",
        "fitted log-log exponents of the Std-UKF's and OC-UKF's time per update within 0.3 of "
        "the Std-EKF's and below 2.5 (quadratic, not cubic), and their ratio to the Std-EKF's "
        "at the largest n at most 2", GROUP_PAPER, nothing, c_ukf_quadratic)
    add("C16", "III", "A UKF with sigma points over the whole state costs O(n^3) per step.",
        "fitted exponent of the full-UKF's time per step (propagation + update) at least 2.5",
        GROUP_PAPER, nothing, c_full_cubic)
    add("C17", "V", "The Std-UKF's regression-based system model becomes observable (its "
        "observability matrix full rank).",
        "nullspace dimension of the Std-UKF's observability matrix at the last step is 0",
        GROUP_PAPER, nothing, c_nullspace(["std-ukf"], lambda k: k == 0))
    add("C18", "VI, (55)-(60)", "The OC-UKF's system model keeps an unobservable subspace of "
        "dimension 3, like the Ideal-EKF's.",
        "nullspace dimension 3 for the OC-UKF and the Ideal-EKF at the last step",
        GROUP_PAPER, nothing, c_nullspace(["oc-ukf", "ideal-ekf"], lambda k: k == 3))
    add("C19", "V-A, [10]", "The Std-EKF gains spurious information: its unobservable "
        "subspace is smaller than 3; the OC-EKF keeps 3.",
        "nullspace dimension below 3 for the Std-EKF and 3 for the OC-EKF",
        GROUP_PAPER, nothing, c_ekf_nullspace)
    # The iSAM claims' rules against ocslam's own smoother, beside them (not counted).
    add(isam_like_id("C5"), "VII-A, Table I", C5_TEXT, "accuracy and consistency: per-run "
        "position RMSE and |ln(NEES/3)| of both below isam-like's", GROUP_ISAM, T1,
        rule_both_superior(["oc-ekf", "oc-ukf"], ISAM_LIKE, BOTH))
    add(isam_like_id("C11"), "VIII-A, Table III", C11_TEXT, "consistency: per-run |ln(NEES/3)| "
        "against the truth, indoor Monte Carlo, of both below isam-like's", GROUP_ISAM, INDOOR,
        rule_both_superior(["oc-ekf", "oc-ukf"], ISAM_LIKE, CONS))
    add(isam_like_id("C13b"), "VIII-B, Table IV", C13B_TEXT, "accuracy: position RMSE against "
        "GPS on the raw log, the OC-UKF below isam-like's (one recording)", GROUP_ISAM,
        victoria("raw"), rule_replay_superior("oc-ukf", [ISAM_LIKE]))
    add(isam_like_id("C14"), "VIII-B, Table IV", C14_TEXT, "cost: OC-UKF/isam-like total CPU "
        "ratio on the graph over 6 repetitions, 95 %% interval of the median within "
        "[1/%.2f, %.2f]" % (COMPARABLE_RATIO, COMPARABLE_RATIO), GROUP_ISAM,
        vp_cpu(ISAM_LIKE), None)
    return C


def clean(c):
    """A comparison record for report.json (no raw differences; infinities as strings)."""
    out = {}
    for k, v in c.items():
        if k == "d":
            continue
        if isinstance(v, float) and math.isinf(v):
            v = "inf" if v > 0 else "-inf"
        out[k] = v
    return out


def judge(claim, data):
    """verdict, comparisons for one data set of the claim (a block or the pooled blocks)."""
    comparisons = claim.fn(data)
    return decide(comparisons), comparisons


def note_small(comparisons):
    """What the test cannot do at this size, said outright."""
    ns = [c["n"] for c in comparisons if c.get("kind", "paired") == "paired"]
    if ns and max(ns) <= 5:
        n = max(ns)
        return ("; with %d paired recording(s) no two-sided test can reach 5 %% (the smallest "
                "two-sided p-value with n = %d is 2/2^%d = %s): undecided by construction."
                % (n, n, n, fmt(2.0 / 2 ** n, 3)))
    return ""


def anees_band(comps, blocks):
    """For a consistency claim on Monte-Carlo blocks: each estimator's fraction of steps whose
    ANEES is inside its 95 % band, per block (the study's own consistency check)."""
    if not blocks or not isinstance(blocks[0], dict) or not any(
            "NEES" in c.get("metric", "") for c in comps):
        return ""
    names = []
    for c in comps:
        for n in (c["a"], c["b"]):
            if n not in names:
                names.append(n)
    parts = []
    for n in names:
        fr = [((by_name(b).get(n) or {}).get("consistency") or {}).get(
            "anees_steps_inside_fraction") for b in blocks]
        if all(f is not None for f in fr):
            parts.append("%s %s" % (LABEL.get(n, n), "/".join("%.0f" % (100 * f) for f in fr)))
    if not parts:
        return ""
    return "; steps with ANEES in its 95 %% band (%%%s): %s" % (
        ", per block" if len(blocks) > 1 else "", ", ".join(parts))


def evaluate(claim, d):
    """The record of one claim: verdict, evidence, comparisons, the blocks' verdicts."""
    rec = {"id": claim.cid, "section": claim.section, "claim": claim.text, "rule": claim.rule,
           "group": claim.group, "comparisons": [], "blocks": [], "seed_sensitive": False}
    try:
        src = claim.source(d)
        if claim.fn is None:  # the source computed the comparisons itself (C14)
            comps = src
            verdict = decide(comps)
        elif src is None:  # deterministic rule over the whole data
            verdict, ev = claim.fn(d)
            rec.update(verdict=verdict, evidence=ev)
            return rec
        else:
            verdict, comps = judge(claim, src)
            if len(src) > 1 and isinstance(src[0], dict) and src[0].get("seed") is not None:
                for block in src:
                    v, _ = judge(claim, [block])
                    rec["blocks"].append({"seed": block.get("seed"), "runs": block.get("runs"),
                                          "verdict": v})
                rec["seed_sensitive"] = len({b["verdict"] for b in rec["blocks"]}) > 1
    except Missing as e:
        rec.update(verdict=NOT_MEASURABLE, evidence=str(e))
        return rec
    ev = "; ".join(describe(c) for c in comps)
    ev += anees_band(comps, src if claim.fn is not None else None)
    excluded = [x for c in comps for x in c.get("excluded", [])]
    if excluded:
        ev += "; left out (failed): " + ", ".join(sorted(set(excluded)))
    ev += note_small(comps)
    rec.update(verdict=verdict, evidence=ev, comparisons=[clean(c) for c in comps])
    return rec


def evaluate_claims(d):
    out = []
    for c in claim_list():
        out.append(evaluate(c, d))
    # The low-noise Table II variant's verdict beside C6-C8's (context, not the verdict).
    low = (d.get("table2") or {}).get("low_noise")
    if low and "error" not in low:
        for rec, claim in zip(out, claim_list()):
            if claim.cid in ("C6", "C7", "C8") and rec["verdict"] != NOT_MEASURABLE:
                try:
                    v, _ = judge(claim, [low])
                    rec["low_noise_verdict"] = v
                    rec["evidence"] += " (table2-low-noise, %d runs: %s)" % (low.get("runs"), v)
                except Missing:
                    pass
    return out


def tally(claims, group=GROUP_PAPER):
    """{verdict: count} over the claims of a group."""
    mine = [c for c in claims if c["group"] == group]
    return {v: sum(1 for c in mine if c["verdict"] == v) for v in VERDICTS}, len(mine)
