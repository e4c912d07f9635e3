"""Numbers as the report prints them. A unit suffix (s, µs, ×) marks a figure as
machine-dependent: the quick report's test masks those (docs/report.md)."""

import math


def fmt(v, digits):
    """A number at `digits` significant digits (fixed notation), '-' for None."""
    if v is None:
        return "-"
    if isinstance(v, float) and not math.isfinite(v):
        return "nan" if math.isnan(v) else "inf" if v > 0 else "-inf"
    if v == 0:
        return "0"
    exp = int(math.floor(math.log10(abs(v))))
    if exp < -3:
        return "%.*e" % (digits - 1, v)
    decimals = max(0, digits - 1 - exp)
    if exp >= 6:
        return "%.3g" % v
    return "%.*f" % (decimals, v)


def secs(v):
    """A time (the unit suffix marks it as machine-dependent, docs/report.md)."""
    if v is None:
        return "-"
    return ("%.3f s" % v) if v < 10 else ("%.1f s" % v)


def usecs(v):
    """A time per call in microseconds (machine-dependent, like secs)."""
    return "-" if v is None else ("%.3g µs" % (1e6 * v))


def ratio(v):
    return "-" if v is None else ("%.2f×" % v)


