"""`ocslam-table --compare` (C++) against the report's statistics (Python) and scipy, on the
committed full report's 50-run Table I study."""

import json
import math
import os
import subprocess
import tempfile

import pytest

from conftest import ROOT, build_dir
from ocslam_report import claims, stats

pytestmark = pytest.mark.app

STUDY = os.path.join(ROOT, "docs", "report-full", "json", "table1.json")
TABLE = os.path.join(build_dir(), "apps", "ocslam-table")
PAIRS = [("oc-ukf", "oc-ekf"), ("oc-ukf", "std-ekf"), ("std-ukf", "std-ekf"),
         ("oc-ekf", "isam-like")]
METRICS = ["robot_position_rmse_m", "robot_heading_rmse_rad", "robot_pose_nees_log_distance"]

try:
    import scipy.stats as scipy_stats
except ImportError:
    scipy_stats = None


def compare_app(a, b):
    if not os.access(TABLE, os.X_OK):
        pytest.skip("ocslam-table is not built in %s" % build_dir())
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "cmp.json")
        argv = [TABLE, "--compare", "%s,%s" % (a, b)]
        for m in METRICS:
            argv += ["--metric", m]
        r = subprocess.run(argv + ["--json", out, STUDY], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
        assert r.returncode == 0, r.stderr
        assert "Wilcoxon" in r.stdout or "wilcoxon" in r.stdout.lower()
        with open(out) as f:
            return json.load(f)


def python_side(a, b, metric):
    res = json.load(open(STUDY))
    if metric.endswith("_log_distance"):
        value = claims.consistency_value()
    else:
        value = claims.metric_value(metric)
    va, fa = claims.per_run([res], a, value)
    vb, fb = claims.per_run([res], b, value)
    return stats.compare(va, vb, fa, fb), [y - x for x, y in zip(va, vb)]


def num(v):
    return float(v) if isinstance(v, str) else v


@pytest.mark.parametrize("a,b", PAIRS)
def test_the_app_and_the_report_give_the_same_numbers(a, b):
    records = compare_app(a, b)
    assert [r["metric"] for r in records] == METRICS
    for rec in records:
        py, _ = python_side(a, b, rec["metric"])
        assert (rec["a"], rec["b"]) == (a, b)
        for key in ("n", "wins", "losses", "ties", "failed_a", "failed_b"):
            assert rec[key] == py[key], key
        for key in ("estimate", "ci_low", "ci_high", "sign_p", "wilcoxon_p"):
            x, y = num(rec[key]), py[key]
            assert (math.isinf(x) and x == y) or x == pytest.approx(y, rel=1e-12, abs=1e-14), key


@pytest.mark.skipif(scipy_stats is None, reason="python3-scipy not installed")
@pytest.mark.parametrize("a,b", PAIRS)
def test_the_apps_p_values_equal_scipys(a, b):
    for rec in compare_app(a, b):
        py, d = python_side(a, b, rec["metric"])
        assert rec["n"] == 50
        if py["failed_a"] or py["failed_b"]:
            continue  # scipy has no notion of a failed run
        assert rec["wilcoxon_p"] == pytest.approx(
            scipy_stats.wilcoxon(d, method="exact").pvalue, abs=1e-6)
        assert rec["sign_p"] == pytest.approx(
            scipy_stats.binomtest(rec["wins"], rec["wins"] + rec["losses"], 0.5).pvalue,
            abs=1e-6)
