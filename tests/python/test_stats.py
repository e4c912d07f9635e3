"""The paired statistics (tools/ocslam_report/stats.py) on hand-computed cases, a published
table of critical values, and scipy where it is installed."""

import math
import random

import pytest

from ocslam_report import stats


def test_sign_test_hand_cases():
    assert stats.sign_test_p(5, 0) == pytest.approx(2 / 32)
    assert stats.sign_test_p(4, 1) == pytest.approx(2 * 6 / 32)
    assert stats.sign_test_p(0, 6) == pytest.approx(2 / 64)
    assert stats.sign_test_p(3, 3) == 1.0
    assert stats.sign_test_p(0, 0) == 1.0


def test_wilcoxon_exact_all_positive():
    p, method = stats.wilcoxon_p([1, 2, 3, 4, 5])
    assert method == "exact" and p == pytest.approx(2 / 32)
    p, _ = stats.wilcoxon_p([0.5, 1.5, 2.5, 3.5, 4.5, 5.5])
    assert p == pytest.approx(2 / 64)
    p, _ = stats.wilcoxon_p([-0.5, -1.5, -2.5, -3.5, -4.5, -5.5])
    assert p == pytest.approx(2 / 64)


def test_wilcoxon_exact_published_example():
    # Hollander & Wolfe's depression scores (also R's wilcox.test example): V = 40, one-sided
    # p = 10/512, two-sided 20/512.
    x = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30]
    y = [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29]
    p, method = stats.wilcoxon_p([a - b for a, b in zip(x, y)])
    assert method == "exact"
    assert p == pytest.approx(20 / 512, abs=1e-12)


# The classic table of two-sided 5 % critical values of the signed-rank statistic: the
# largest t with P(T <= t) <= 0.025.
CRITICAL_005 = {6: 0, 7: 2, 8: 3, 9: 5, 10: 8, 11: 10, 12: 13, 13: 17, 14: 21, 15: 25, 16: 29,
                17: 34, 18: 40, 19: 46, 20: 52, 25: 89, 30: 137}


@pytest.mark.parametrize("n,t", sorted(CRITICAL_005.items()))
def test_exact_distribution_matches_the_published_critical_values(n, t):
    assert stats.signed_rank_cdf(n, t) <= 0.025 < stats.signed_rank_cdf(n, t + 1)
    # and the interval's rank is one above it
    assert stats.hl_rank(n, 0.95) == t + 1


def test_no_interval_below_six_pairs():
    assert stats.hl_rank(5, 0.95) == 0
    est, lo, hi = stats.hodges_lehmann([1, 2, 3, 4, 5])
    assert est == 3 and lo == -math.inf and hi == math.inf


def test_wilcoxon_normal_approximation_with_zero_and_ties_by_hand():
    d = [1, 1, 2, -3, 0]
    # zero dropped: |d| = 1, 1, 2, 3 -> ranks 1.5, 1.5, 3, 4; T+ = 6
    m, t_plus = 4, 6.0
    mean = m * (m + 1) / 4
    var = m * (m + 1) * (2 * m + 1) / 24 - (2 ** 3 - 2) / 48
    z = (t_plus - mean - 0.5) / math.sqrt(var)
    p, method = stats.wilcoxon_p(d)
    assert method == "normal"
    assert p == pytest.approx(math.erfc(z / math.sqrt(2)), abs=1e-14)


def test_hodges_lehmann_by_hand():
    # Walsh averages of {1, 2, 3}: 1, 1.5, 2, 2, 2.5, 3
    est, _, _ = stats.hodges_lehmann([1, 2, 3])
    assert est == 2
    est, _, _ = stats.hodges_lehmann([0, 10])  # 0, 5, 10
    assert est == 5
    # n = 6 all positive: C = 1, the interval is the smallest to the largest Walsh average
    est, lo, hi = stats.hodges_lehmann([1, 2, 3, 4, 5, 6])
    assert (lo, hi) == (1, 6) and est == 3.5


def test_failures_are_losses_and_double_failures_ties():
    c = stats.compare([1, 1, 1, 1], [2, 2, 2, 2], failed_a=[True, False, False, True],
                      failed_b=[False, False, False, True])
    assert (c["wins"], c["losses"], c["ties"]) == (2, 1, 1)
    assert (c["failed_a"], c["failed_b"]) == (2, 1)


def test_swapping_the_estimators_mirrors_the_comparison():
    rng = random.Random(7)
    a = [rng.gauss(1, 0.3) for _ in range(40)]
    b = [x + rng.gauss(0.1, 0.2) for x in a]
    ab, ba = stats.compare(a, b), stats.compare(b, a)
    assert (ab["wins"], ab["losses"]) == (ba["losses"], ba["wins"])
    assert ab["estimate"] == pytest.approx(-ba["estimate"])
    assert ab["ci_low"] == pytest.approx(-ba["ci_high"])
    assert ab["wilcoxon_p"] == pytest.approx(ba["wilcoxon_p"])
    assert ab["sign_p"] == pytest.approx(ba["sign_p"])


def test_interval_widens_with_confidence_and_covers_the_estimate():
    rng = random.Random(3)
    d = [rng.gauss(0.2, 1) for _ in range(120)]  # normal approximation for the interval
    e, lo95, hi95 = stats.hodges_lehmann(d, 0.95)
    _, lo99, hi99 = stats.hodges_lehmann(d, 0.99)
    assert lo99 <= lo95 <= e <= hi95 <= hi99


def test_holm_levels():
    assert stats.holm_levels([0.01, 0.04, 0.03]) == pytest.approx([0.05 / 3, 0.05, 0.05 / 2])


def test_median_interval_by_hand():
    # n = 9: P(Bin(9, 1/2) <= 1) = 10/512 <= 0.025 < P(<= 2) = 46/512, so k = 2
    xs = list(range(1, 10))
    assert stats.median_interval(xs) == (2, 8)
    assert stats.median_interval([1, 2, 3, 4, 5]) == (-math.inf, math.inf)


try:
    import scipy.stats as scipy_stats  # noqa: F811
except ImportError:  # the cross-checks below skip
    scipy_stats = None

needs_scipy = pytest.mark.skipif(scipy_stats is None, reason="python3-scipy not installed")


@needs_scipy
@pytest.mark.parametrize("seed", range(5))
def test_fifty_runs_match_scipy(seed):
    rng = random.Random(seed)
    a = [rng.lognormvariate(0, 0.4) for _ in range(50)]
    b = [x * rng.lognormvariate(0.03 * seed, 0.2) for x in a]
    c = stats.compare(a, b)
    d = [y - x for x, y in zip(a, b)]
    assert c["wilcoxon_method"] == "exact"
    assert c["wilcoxon_p"] == pytest.approx(
        scipy_stats.wilcoxon(d, method="exact").pvalue, abs=1e-6)
    assert c["sign_p"] == pytest.approx(
        scipy_stats.binomtest(c["wins"], c["wins"] + c["losses"], 0.5).pvalue, abs=1e-6)


@needs_scipy
def test_two_hundred_runs_with_ties_match_scipys_normal_approximation():
    rng = random.Random(11)
    d = [round(rng.gauss(0.1, 1), 1) for _ in range(200)]  # ties and zeros
    p, method = stats.wilcoxon_p(d)
    assert method == "normal"
    ref = scipy_stats.wilcoxon(d, zero_method="wilcox", correction=True, method="approx")
    assert p == pytest.approx(ref.pvalue, abs=1e-9)
