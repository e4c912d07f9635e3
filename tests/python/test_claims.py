"""Every claim rule of the report (tools/ocslam_report/claims.py) on fabricated per-run data
whose verdict is known by construction."""

import pytest

from fabricate import mc_result, replay_result, runs, shifted
from ocslam_report import claims as C

N = 50


def claim(cid):
    return next(c for c in C.claim_list() if c.cid == cid)


def verdict(cid, d):
    return C.evaluate(claim(cid), d)


def table(blocks):
    """rep.data["table1"]-shaped: the first block's result with every block."""
    main = dict(blocks[0])
    main["blocks"] = blocks
    return main


def range_bearing(better, worse_rmse=1.0, seed=0, **kw):
    """A Table I block where `better` has RMSE 0.7 of the others and NEES near 3, the others
    RMSE worse_rmse and NEES near 6; with the Ideal-EKF near 3."""
    base = runs(N, worse_rmse, 6.0, seed=seed, rmse_sd=0.2, nees_sd=0.5)
    names = ["ideal-ekf", "std-ekf", "fej-ekf", "oc-ekf", "std-ukf", "oc-ukf", "isam-like",
             "isam-1.6"]
    est = {}
    for k, n in enumerate(names):
        if n == better or n == "ideal-ekf":
            est[n] = shifted(base, 0.7, nees=3.0, seed=seed + k, jitter=0.05)
        else:
            est[n] = shifted(base, 1.0, nees=6.0, seed=seed + k, jitter=0.05)
    est.update(kw)
    return mc_result(est, seed=seed + 1)


def symmetric(names, n=N, seed=0):
    """Pairs of estimators whose per-run differences are exactly symmetric about 0."""
    base = runs(n, 1.0, 3.0, seed=seed, rmse_sd=0.1, nees_sd=0.1)
    out = {}
    for k, name in enumerate(names):
        rs = []
        for i, r in enumerate(base):
            s = dict(r)
            sign = 1 if (i % 2 == 0) == (k % 2 == 0) else -1
            s["robot_position_rmse_m"] = r["robot_position_rmse_m"] + 0.01 * sign * (i // 2 + 1)
            s["robot_pose_nees"] = 3.0 * (1.0 + 0.01 * sign * (i // 2 + 1))
            rs.append(s)
        out[name] = rs
    return out


@pytest.mark.parametrize("cid", ["C2", "C3"])
def test_accuracy_and_consistency_claims_hold_when_the_ocukf_is_better(cid):
    d = {"table1": table([range_bearing("oc-ukf", seed=s) for s in range(4)])}
    r = verdict(cid, d)
    assert r["verdict"] == C.HOLDS, r["evidence"]
    assert [b["verdict"] for b in r["blocks"]] == [C.HOLDS] * 4
    assert not r["seed_sensitive"]
    for comp in r["comparisons"]:
        assert comp["n"] == 4 * N and comp["wins"] == 4 * N
        for key in ("a", "b", "metric", "n", "wins", "losses", "ties", "failed_a", "failed_b",
                    "estimate", "ci_low", "ci_high", "sign_p", "wilcoxon_p"):
            assert key in comp


@pytest.mark.parametrize("cid", ["C2", "C3"])
def test_they_do_not_hold_when_the_ocukf_is_worse(cid):
    other = "std-ekf" if cid == "C2" else "oc-ekf"
    d = {"table1": table([range_bearing(other, seed=s) for s in range(4)])}
    assert verdict(cid, d)["verdict"] == C.FAILS


def test_no_difference_is_undecided():
    names = ["ideal-ekf", "std-ekf", "oc-ekf", "std-ukf", "oc-ukf", "isam-like", "isam-1.6"]
    d = {"table1": table([mc_result(symmetric(names, seed=s), seed=s + 1) for s in range(4)])}
    for cid in ("C1", "C2", "C3", "C5", "C5 (isam-like)"):
        assert verdict(cid, d)["verdict"] == C.UNDECIDED, cid


def test_blocks_that_disagree_are_flagged_seed_sensitive():
    blocks = [range_bearing("oc-ukf", seed=0)] * 3 + [range_bearing("oc-ekf", seed=9)]
    r = verdict("C3", {"table1": table(blocks)})
    assert [b["verdict"] for b in r["blocks"]] == [C.HOLDS] * 3 + [C.FAILS]
    assert r["seed_sensitive"]


@pytest.mark.parametrize("cid,smoother", [("C11", "isam-1.6"), ("C11 (isam-like)", "isam-like")])
def test_consistency_is_the_distance_from_three_not_lower_nees(cid, smoother):
    # Every NEES below 3: the OC filters at 2.8, the smoother at 1.2 (lower, yet less
    # consistent); the other smoother's figures would say the opposite and are not read.
    other = "isam-like" if smoother == "isam-1.6" else "isam-1.6"
    base = runs(N, 1.0, 2.8, seed=4, rmse_sd=0.1, nees_sd=0.05)
    mc = mc_result({"oc-ekf": shifted(base, 1.0, seed=1, jitter=0.02),
                    "oc-ukf": shifted(base, 1.0, seed=2, jitter=0.02),
                    smoother: shifted(base, 1.0, nees=1.2, seed=3, jitter=0.02),
                    other: shifted(base, 1.0, nees=2.9, seed=3, jitter=0.02)})
    r = verdict(cid, {"indoor": {"mc": mc}})
    assert r["verdict"] == C.HOLDS, r["evidence"]
    assert r["group"] == (C.GROUP_PAPER if smoother == "isam-1.6" else C.GROUP_ISAM)
    # and NEES far above 3 is as inconsistent as far below
    mc = mc_result({"oc-ekf": shifted(base, 1.0, nees=9.0, seed=1, jitter=0.02),
                    "oc-ukf": shifted(base, 1.0, nees=8.0, seed=2, jitter=0.02),
                    smoother: shifted(base, 1.0, nees=2.9, seed=3, jitter=0.02),
                    other: shifted(base, 1.0, nees=1.2, seed=3, jitter=0.02)})
    assert verdict(cid, {"indoor": {"mc": mc}})["verdict"] == C.FAILS


def test_closest_to_the_ideal_ekf_is_per_run():
    base = runs(N, 1.0, 4.0, seed=5, rmse_sd=0.1, nees_sd=1.0)
    est = {"ideal-ekf": base,
           "oc-ukf": shifted(base, 1.1, nees=None, seed=1),
           "std-ekf": shifted(base, 1.1, nees=12.0, seed=2, jitter=0.1),
           "oc-ekf": shifted(base, 1.1, nees=7.0, seed=3, jitter=0.1),
           "std-ukf": shifted(base, 1.1, nees=10.0, seed=4, jitter=0.1)}
    for r in est["oc-ukf"]:
        r["robot_pose_nees"] *= 1.05  # the ideal's NEES of the same run, 5 % off
    d = {"table1": table([mc_result(est)])}
    assert verdict("C1", d)["verdict"] == C.HOLDS
    est["oc-ukf"] = shifted(base, 1.1, nees=20.0, seed=1, jitter=0.1)
    assert verdict("C1", {"table1": table([mc_result(est)])})["verdict"] == C.FAILS


def test_c4_gain_in_nees_larger_than_in_rmse():
    base = runs(N, 1.0, 6.0, seed=6, rmse_sd=0.2, nees_sd=0.3)
    ukf = shifted(base, 0.95, nees=3.2, seed=1, jitter=0.02)  # small RMSE gain, big NEES gain
    d = {"table1": table([mc_result({"oc-ekf": base, "oc-ukf": ukf})])}
    assert verdict("C4", d)["verdict"] == C.HOLDS
    ukf = shifted(base, 0.5, nees=5.8, seed=1, jitter=0.02)  # big RMSE gain, tiny NEES gain
    d = {"table1": table([mc_result({"oc-ekf": base, "oc-ukf": ukf})])}
    assert verdict("C4", d)["verdict"] == C.FAILS


def test_c5_needs_both_oc_filters_better_than_isam_16_and_its_isam_like_row_than_isam_like():
    d = {"table1": table([range_bearing("isam-1.6", seed=s) for s in range(2)])}
    assert verdict("C5", d)["verdict"] == C.FAILS
    base = runs(N, 1.0, 6.0, seed=7, rmse_sd=0.2, nees_sd=0.3)
    # Each row reads its own smoother: isam-1.6 behind the OC filters, isam-like ahead of them.
    oc = {"oc-ekf": shifted(base, 0.7, nees=3.0, seed=1, jitter=0.05),
          "oc-ukf": shifted(base, 0.7, nees=3.0, seed=2, jitter=0.05)}
    both = dict(oc, **{"isam-1.6": base, "isam-like": shifted(base, 0.5, nees=3.0, seed=3)})
    assert verdict("C5", {"table1": table([mc_result(both)])})["verdict"] == C.HOLDS
    assert verdict("C5 (isam-like)", {"table1": table([mc_result(both)])})["verdict"] == C.FAILS
    est = {"oc-ekf": shifted(base, 0.7, nees=3.0, seed=1, jitter=0.05),
           "oc-ukf": shifted(base, 0.7, nees=3.0, seed=2, jitter=0.05), "isam-1.6": base}
    r = verdict("C5", {"table1": table([mc_result(est)])})
    assert r["verdict"] == C.HOLDS
    assert {c["b"] for c in r["comparisons"]} == {"isam-1.6"}
    # without isam-like's runs its row cannot be decided
    assert verdict("C5 (isam-like)", {"table1": table([mc_result(est)])})["verdict"] == \
        C.NOT_MEASURABLE


@pytest.mark.parametrize("cid,a,b", [("C6", "std-ukf", "std-ekf"), ("C7", "oc-ukf", "oc-ekf")])
def test_bearing_only_claims(cid, a, b):
    base = runs(N, 1.0, 6.0, seed=8, rmse_sd=0.2, nees_sd=0.3)
    good = {a: shifted(base, 0.6, nees=3.1, seed=1, jitter=0.05), b: base}
    d = {"table2": {"plain": table([mc_result(good)]), "low_noise": mc_result(good)}}
    r = verdict(cid, d)
    assert r["verdict"] == C.HOLDS
    bad = {a: base, b: shifted(base, 0.6, nees=3.1, seed=1, jitter=0.05)}
    d = {"table2": {"plain": table([mc_result(bad)]), "low_noise": mc_result(good)}}
    assert verdict(cid, d)["verdict"] == C.FAILS
    # the low-noise variant's verdict is shown beside the claim's
    rec = next(x for x in C.evaluate_claims(d) if x["id"] == cid)
    assert rec["low_noise_verdict"] == C.HOLDS


def test_c8_comparable_is_an_equivalence_within_ten_percent():
    base = runs(N, 1.0, 3.0, seed=9, rmse_sd=0.2, nees_sd=0.3)
    close = {"ideal-ekf": base, "oc-ukf": shifted(base, 1.01, seed=1, jitter=0.01)}
    for r, s in zip(close["oc-ukf"], base):
        r["robot_pose_nees"] = s["robot_pose_nees"] * 1.01
    d = {"table2": {"plain": table([mc_result(close)])}}
    assert verdict("C8", d)["verdict"] == C.HOLDS
    far = {"ideal-ekf": base, "oc-ukf": shifted(base, 1.5, seed=1, jitter=0.02)}
    d = {"table2": {"plain": table([mc_result(far)])}}
    assert verdict("C8", d)["verdict"] == C.FAILS


def test_c9_indoor_accuracy():
    base = runs(N, 0.3, 3.0, seed=10, rmse_sd=0.05, nees_sd=0.3)
    est = {"oc-ukf": shifted(base, 0.9, seed=1, jitter=0.01), "std-ekf": base,
           "std-ukf": shifted(base, 1.0, seed=2, jitter=0.01),
           "oc-ekf": shifted(base, 1.0, seed=3, jitter=0.01)}
    assert verdict("C9", {"indoor": {"mc": mc_result(est)}})["verdict"] == C.HOLDS
    est["oc-ekf"] = shifted(base, 0.8, seed=3, jitter=0.01)
    assert verdict("C9", {"indoor": {"mc": mc_result(est)}})["verdict"] == C.FAILS


def mrclam(robots):
    return {"mrclam": {"folders": {"mrclam7": {str(k + 1): {"vs_vicon": r}
                                               for k, r in enumerate(robots)}}}}


def test_c10_five_robots_cannot_decide_and_says_so():
    robots = [replay_result({"oc-ukf": 0.5, "std-ekf": 1.0, "std-ukf": 1.0, "oc-ekf": 1.0})
              for _ in range(5)]
    r = verdict("C10", mrclam(robots))
    assert r["verdict"] == C.UNDECIDED
    assert all(c["wins"] == 5 for c in r["comparisons"])
    assert "no two-sided test can reach 5 %" in r["evidence"]


def test_c10_compares_only_where_both_scored_and_lists_the_failures():
    robots = [replay_result({"oc-ukf": 0.5, "std-ekf": 1.0, "std-ukf": 1.0, "oc-ekf": 1.0})
              for _ in range(4)]
    robots.insert(0, replay_result({"oc-ukf": 0.5, "std-ekf": 1.0, "std-ukf": 1.0,
                                    "oc-ekf": 9.0}, failed=("oc-ekf",)))
    r = verdict("C10", mrclam(robots))
    ns = {c["b"]: c["n"] for c in r["comparisons"]}
    assert ns == {"std-ekf": 5, "std-ukf": 5, "oc-ekf": 4}
    assert "mrclam7 robot 1: OC-EKF failed" in r["evidence"]
    # ten robots that all favour the OC-UKF can decide
    robots = [replay_result({"oc-ukf": 0.5 + 0.01 * k, "std-ekf": 1.0, "std-ukf": 1.0,
                             "oc-ekf": 1.0}) for k in range(10)]
    assert verdict("C10", mrclam(robots))["verdict"] == C.HOLDS


def cpu_runs(ratio_ukf, sd=0.01, seed=0):
    ekf = runs(N, 1.0, 3.0, seed=seed, cpu=1.0, cpu_sd=0.1)
    ukf = shifted(ekf, cpu_factor=ratio_ukf, seed=seed + 1, jitter=sd)
    return mc_result({"std-ekf": ekf, "oc-ekf": ekf, "std-ukf": ukf, "oc-ukf": ukf})


def test_c12_cpu_ratio_against_the_papers_threshold():
    assert verdict("C12", {"indoor": {"mc": cpu_runs(1.02)}})["verdict"] == C.HOLDS
    assert verdict("C12", {"indoor": {"mc": cpu_runs(1.6)}})["verdict"] == C.FAILS
    assert verdict("C12", {"indoor": {"mc": cpu_runs(1.10, sd=0.05)}})["verdict"] == C.UNDECIDED
    # without per-run CPU times the claim is not measurable, never decided
    mc = cpu_runs(1.0)
    for f in mc["filters"]:
        for r in f["per_run"]:
            del r["cpu_time_s"]
    assert verdict("C12", {"indoor": {"mc": mc}})["verdict"] == C.NOT_MEASURABLE


def test_c13_one_recording_is_undecided():
    d = {"victoria": {"raw": replay_result({"oc-ukf": 3.0, "oc-ekf": 6.0, "isam-like": 4.0,
                                            "isam-1.6": 5.0})}}
    for cid, b in (("C13", "oc-ekf"), ("C13b", "isam-1.6"), ("C13b (isam-like)", "isam-like")):
        r = verdict(cid, d)
        assert r["verdict"] == C.UNDECIDED
        assert r["comparisons"][0]["wins"] == 1
        assert r["comparisons"][0]["b"] == b


def test_c14_cpu_ratio_over_repetitions():
    # isam-1.6 timed the paper's way: its total less its marginal covariances (half its time
    # here) and the association; isam-like's row by its total.
    def reps(a, b, n=6):
        return [{"filters": [{"name": "oc-ukf", "cpu_time_s": a * (1 + 0.01 * k)},
                             {"name": "isam-like", "cpu_time_s": b},
                             {"name": "isam-1.6", "cpu_time_s": 2 * b + 0.1,
                              "counters": {"covariance_cpu_s": b, "association_cpu_s": 0.1}}]}
                for k in range(n)]
    for cid in ("C14", "C14 (isam-like)"):
        assert verdict(cid, {"victoria": {"graph_cpu_repeats": reps(0.03, 0.9)}})["verdict"] \
            == C.FAILS, cid
        assert verdict(cid, {"victoria": {"graph_cpu_repeats": reps(1.0, 1.0)}})["verdict"] \
            == C.HOLDS, cid
        # a range straddling the threshold is undecided
        r = verdict(cid, {"victoria": {"graph_cpu_repeats": reps(1.08, 1.0)}})
        assert r["verdict"] == C.UNDECIDED, cid
        # five repetitions cannot bound the median at 95 % (P(all on one side) = 1/16)
        assert verdict(cid, {"victoria": {"graph_cpu_repeats": reps(1.0, 1.0, 5)}})["verdict"] \
            == C.NOT_MEASURABLE, cid
    r = verdict("C14", {"victoria": {"graph_cpu_repeats": reps(1.0, 1.0)}})
    assert r["comparisons"][0]["b"] == "isam-1.6"
    assert r["comparisons"][0]["median"] == pytest.approx(1.025, rel=1e-6)  # 1.0..1.05 over 1.0
    # without its covariance counter isam-1.6 cannot be timed the paper's way
    bare = reps(1.0, 1.0)
    for r in bare:
        del r["filters"][2]["counters"]
    assert verdict("C14", {"victoria": {"graph_cpu_repeats": bare}})["verdict"] == \
        C.NOT_MEASURABLE


def cost(std_ekf, std_ukf, oc_ukf, full):
    ns = [50, 100, 200, 400]
    pts = []
    for n in ns:
        u = {"std-ekf": 1e-9 * n ** std_ekf, "std-ukf": 1e-9 * n ** std_ukf,
             "oc-ukf": 1e-9 * n ** oc_ukf, "full-ukf": 1e-9 * n ** full}
        pts.append({"n": n, "update_s": u, "propagation_s": dict(u)})
    ex = {k: {"update": v} for k, v in (("std-ekf", std_ekf), ("std-ukf", std_ukf),
                                        ("oc-ukf", oc_ukf))}
    return {"cost": {"scaling": {"points": pts, "exponents": ex}}}


def test_cost_exponent_claims():
    assert verdict("C15", cost(2.0, 2.05, 2.1, 3.0))["verdict"] == C.HOLDS
    assert verdict("C15", cost(2.0, 2.9, 2.1, 3.0))["verdict"] == C.FAILS
    assert verdict("C16", cost(2.0, 2.0, 2.0, 3.0))["verdict"] == C.HOLDS
    assert verdict("C16", cost(2.0, 2.0, 2.0, 2.0))["verdict"] == C.FAILS


def obs(**dims):
    return {"observability": {"rows": [{"estimator": k.replace("_", "-"), "nullspace_dim": v}
                                       for k, v in dims.items()]}}


def test_observability_claims():
    good = obs(std_ukf=0, oc_ukf=3, ideal_ekf=3, std_ekf=2, oc_ekf=3)
    for cid in ("C17", "C18", "C19"):
        assert verdict(cid, good)["verdict"] == C.HOLDS, cid
    bad = obs(std_ukf=1, oc_ukf=2, ideal_ekf=3, std_ekf=3, oc_ekf=3)
    for cid in ("C17", "C18", "C19"):
        assert verdict(cid, bad)["verdict"] == C.FAILS, cid


def test_a_study_that_did_not_run_is_not_measurable():
    for cid in [c.cid for c in C.claim_list()]:
        assert verdict(cid, {})["verdict"] == C.NOT_MEASURABLE, cid


def test_failed_runs_count_against_the_estimator_that_failed():
    blk = range_bearing("oc-ukf", seed=0)
    for f in blk["filters"]:
        if f["name"] == "oc-ukf":
            for r in f["per_run"][:30]:
                r["failed"] = True
    r = verdict("C3", {"table1": table([blk])})
    rmse = r["comparisons"][0]
    assert rmse["failed_a"] == 30 and rmse["losses"] == 30
    assert r["verdict"] != C.HOLDS


def test_the_tally_counts_the_papers_claims_with_isam_16_and_not_the_isam_like_rows():
    recs = C.evaluate_claims({})
    counts, total = C.tally(recs)
    assert total == len([c for c in C.claim_list() if c.group == C.GROUP_PAPER]) == 20
    paper = {c.cid for c in C.claim_list() if c.group == C.GROUP_PAPER}
    assert {"C5", "C11", "C13b", "C14"} <= paper
    assert {c.cid for c in C.claim_list() if c.group == C.GROUP_ISAM} == {
        "C5 (isam-like)", "C11 (isam-like)", "C13b (isam-like)", "C14 (isam-like)"}
