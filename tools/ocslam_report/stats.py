"""Paired comparisons of two estimators, run by run (docs/statistics.md).

The same definitions as lib/ocslam/eval/paired_comparison.h (`ocslam-table --compare`); the
test suite checks that both give the same numbers, and both against scipy. Standard library
only.

For estimators A and B and a per-run metric where lower is better, d_i = m(B, i) - m(A, i):
positive means A did better in run i. A run where one estimator failed counts as a loss for it
(d = -inf when A failed, +inf when B failed, 0 when both did).
"""

import math
from statistics import NormalDist

INF = float("inf")
EXACT_MAX_N = 50  # exact null distributions up to this many differences


def _signed_rank_counts(n):
    """counts[t] = number of subsets of {1..n} summing to t (the null distribution of the
    Wilcoxon signed-rank statistic, times 2^n)."""
    total = n * (n + 1) // 2
    counts = [0] * (total + 1)
    counts[0] = 1
    top = 0
    for k in range(1, n + 1):
        top += k
        for t in range(top, k - 1, -1):
            counts[t] += counts[t - k]
    return counts


_COUNTS = {}


def signed_rank_counts(n):
    if n not in _COUNTS:
        _COUNTS[n] = _signed_rank_counts(n)
    return _COUNTS[n]


def signed_rank_cdf(n, t):
    """P(T <= t) for the signed-rank statistic of n differences under the null."""
    if t < 0:
        return 0.0
    counts = signed_rank_counts(n)
    t = min(int(math.floor(t)), len(counts) - 1)
    return math.fsum(counts[: t + 1]) / 2.0 ** n


def sign_test_p(wins, losses):
    """Two-sided exact sign test (ties already dropped): scipy.stats.binomtest(wins, wins +
    losses, 0.5).pvalue."""
    m = wins + losses
    if m == 0:
        return 1.0
    k = min(wins, losses)
    tail = math.fsum(math.comb(m, j) for j in range(k + 1)) / 2.0 ** m
    return min(1.0, 2.0 * tail)


def _ranks(values):
    """Average ranks (1-based) of `values`; and the sizes of the groups of tied values."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    ranks = [0.0] * len(values)
    groups = []
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        r = (i + j + 2) / 2.0
        for k in range(i, j + 1):
            ranks[order[k]] = r
        groups.append(j - i + 1)
        i = j + 1
    return ranks, groups


def wilcoxon_p(d):
    """Two-sided Wilcoxon signed-rank p-value, zeros dropped (scipy's zero_method='wilcox').
    Exact when at most 50 differences remain, none was zero and no two magnitudes tie; the
    normal approximation with tie and continuity correction otherwise. Returns (p, method)."""
    nz = [x for x in d if x != 0]
    m = len(nz)
    if m == 0:
        return 1.0, "normal"
    ranks, groups = _ranks([abs(x) for x in nz])
    t_plus = math.fsum(r for r, x in zip(ranks, nz) if x > 0)
    exact = m <= EXACT_MAX_N and m == len(d) and all(g == 1 for g in groups)
    if exact:
        t = int(round(t_plus))
        lower = signed_rank_cdf(m, t)
        upper = 1.0 - signed_rank_cdf(m, t - 1)
        return min(1.0, 2.0 * min(lower, upper)), "exact"
    mean = m * (m + 1) / 4.0
    var = m * (m + 1) * (2 * m + 1) / 24.0 - sum(g ** 3 - g for g in groups) / 48.0
    if var <= 0:
        return 1.0, "normal"
    diff = t_plus - mean
    z = (diff - 0.5 * ((diff > 0) - (diff < 0))) / math.sqrt(var)
    return min(1.0, math.erfc(abs(z) / math.sqrt(2.0))), "normal"


def _walsh_average(a, b):
    s = a + b
    return 0.0 if math.isnan(s) else s / 2.0  # +inf + -inf: one failure each way


def hl_rank(n, confidence):
    """C: the interval is the C-th smallest to the C-th largest Walsh average (0: unbounded)."""
    alpha = 1.0 - confidence
    if n <= EXACT_MAX_N:
        counts = signed_rank_counts(n)
        cum, c = 0, 0
        for t, k in enumerate(counts):
            cum += k
            if cum / 2.0 ** n <= alpha / 2.0:
                c = t + 1
            else:
                break
        return c
    z = NormalDist().inv_cdf(1.0 - alpha / 2.0)
    c = math.floor(n * (n + 1) / 4.0 - z * math.sqrt(n * (n + 1) * (2 * n + 1) / 24.0))
    return max(0, c)


def hodges_lehmann(d, confidence=0.95):
    """(estimate, low, high): the median of the Walsh averages of all n differences and its
    distribution-free interval at `confidence`."""
    n = len(d)
    if n == 0:
        return None, -INF, INF
    w = sorted(_walsh_average(d[i], d[j]) for i in range(n) for j in range(i, n))
    big_n = len(w)
    est = w[big_n // 2] if big_n % 2 else (w[big_n // 2 - 1] + w[big_n // 2]) / 2.0
    if math.isnan(est):
        est = 0.0
    c = hl_rank(n, confidence)
    if c <= 0:
        return est, -INF, INF
    return est, w[c - 1], w[big_n - c]


def differences(a, b, failed_a, failed_b):
    """d_i = b_i - a_i; -inf where only A failed, +inf where only B did, 0 where both did."""
    out = []
    for x, y, f, g in zip(a, b, failed_a, failed_b):
        out.append(0.0 if f and g else -INF if f else INF if g else y - x)
    return out


def compare(a, b, failed_a=None, failed_b=None, confidence=0.95, name_a="A", name_b="B",
            metric="metric"):
    """Paired comparison of per-run values a[i] (estimator A) and b[i] (B), lower is better.
    A record with the keys of `ocslam-table --compare --json`."""
    n = len(a)
    if len(b) != n:
        raise ValueError("paired samples of different sizes")
    fa = list(failed_a) if failed_a is not None else [False] * n
    fb = list(failed_b) if failed_b is not None else [False] * n
    d = differences(a, b, fa, fb)
    return compare_differences(d, sum(map(bool, fa)), sum(map(bool, fb)), confidence, name_a,
                               name_b, metric)


def compare_differences(d, failed_a=0, failed_b=0, confidence=0.95, name_a="A", name_b="B",
                        metric="metric"):
    """The record for differences d (positive: A better) already formed."""
    wins = sum(1 for x in d if x > 0)
    losses = sum(1 for x in d if x < 0)
    est, lo, hi = hodges_lehmann(d, confidence)
    wp, method = wilcoxon_p(d)
    return {"a": name_a, "b": name_b, "metric": metric, "n": len(d), "wins": wins,
            "losses": losses, "ties": len(d) - wins - losses, "failed_a": failed_a,
            "failed_b": failed_b, "estimate": est, "ci_low": lo, "ci_high": hi,
            "confidence": confidence, "sign_p": sign_test_p(wins, losses), "wilcoxon_p": wp,
            "wilcoxon_method": method}


def holm_levels(p_values, alpha=0.05):
    """Holm's step-down levels: the comparison with the k-th smallest p (k = 0, 1, ...) of m is
    tested at alpha / (m - k). Returns one level per comparison, in the given order."""
    m = len(p_values)
    order = sorted(range(m), key=lambda i: p_values[i])
    levels = [alpha] * m
    for k, i in enumerate(order):
        levels[i] = alpha / (m - k)
    return levels


def median(xs):
    s = sorted(xs)
    n = len(s)
    if n == 0:
        return None
    return s[n // 2] if n % 2 else (s[n // 2 - 1] + s[n // 2]) / 2.0


def median_interval(xs, confidence=0.95):
    """Distribution-free interval for the median: order statistics [x_(k), x_(n+1-k)] with k the
    largest such that P(Bin(n, 1/2) <= k - 1) <= (1 - confidence) / 2; unbounded when none."""
    s = sorted(xs)
    n = len(s)
    alpha = 1.0 - confidence
    k, cum = 0, 0.0
    for j in range(n + 1):
        cum += math.comb(n, j) / 2.0 ** n
        if cum <= alpha / 2.0:
            k = j + 1
        else:
            break
    if k <= 0:
        return -INF, INF
    return s[k - 1], s[n - k]
