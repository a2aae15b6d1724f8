"""Statistics a reviewer asks of a campaign table (campaign_report.py): a 95 % confidence
interval for each cell's mean, and paired comparisons of each law against a reference law over
the same seeds.

- The interval is the percentile bootstrap of the mean (Efron and Tibshirani 1993, §13): 2,000
  resamples of the runs with replacement, the 2.5 % and 97.5 % quantiles of their means. Its
  random generator is seeded from the cell's name, so a report is the same on every rerun.
- A paired comparison takes the runs of the two laws with the same (scenario, setting, seed) —
  the same disturbance phases, initial conditions and noise — where the metric is defined for
  both, and reports the mean of the differences (law − reference), its bootstrap interval, and
  the two-sided Wilcoxon signed-rank test's p-value (scipy.stats.wilcoxon; zero differences
  dropped, as Wilcoxon's own procedure; exact for fewer than 50 pairs, normal beyond).
"""
import math
import random
import zlib
from collections import OrderedDict

RESAMPLES = 2000
LEVEL = 0.95



def number(text):
    """A CSV cell as a float; an empty or non-numeric cell is NaN."""
    if text is None or text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        return math.nan


def ranked(summary):
    """The summary rows in rank order within each (scenario, setting) group, the groups in the
    campaign's order."""
    order = OrderedDict()
    for row in summary:
        order.setdefault((row["scenario"], row["setting"]), []).append(row)
    return [row for rows in order.values() for row in sorted(rows, key=lambda r: r["rank"])]


def _rng(name):
    return random.Random(zlib.crc32(name.encode("utf-8")))


def _quantile(sorted_values, q):
    """Linear interpolation between order statistics (numpy's default)."""
    if not sorted_values:
        return math.nan
    pos = q * (len(sorted_values) - 1)
    lo = math.floor(pos)
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (pos - lo) * (sorted_values[hi] - sorted_values[lo])


def bootstrap_ci(values, name, resamples=RESAMPLES, level=LEVEL):
    """(low, high) of the mean of `values` (the finite ones); (nan, nan) with fewer than two.
    `name` seeds the resampling (the same interval on every rerun)."""
    v = [x for x in values if x is not None and math.isfinite(x)]
    if len(v) < 2:
        return math.nan, math.nan
    if max(v) == min(v):
        return v[0], v[0]
    rng = _rng(name)
    n = len(v)
    means = sorted(sum(v[rng.randrange(n)] for _ in range(n)) / n for _ in range(resamples))
    tail = (1.0 - level) / 2.0
    return _quantile(means, tail), _quantile(means, 1.0 - tail)


def signed_rank_p(differences):
    """Two-sided p-value of the Wilcoxon signed-rank test; nan with no non-zero difference."""
    d = [x for x in differences if x != 0.0]
    if not d:
        return math.nan
    try:
        from scipy.stats import wilcoxon
    except ImportError:  # the normal approximation with the tie correction, by hand
        return _signed_rank_normal(d)
    return float(wilcoxon(d, zero_method="wilcox", alternative="two-sided").pvalue)


def _signed_rank_normal(d):
    order = sorted(range(len(d)), key=lambda i: abs(d[i]))
    ranks = [0.0] * len(d)
    i = 0
    ties = 0.0
    while i < len(order):
        j = i
        while j + 1 < len(order) and abs(d[order[j + 1]]) == abs(d[order[i]]):
            j += 1
        for k in range(i, j + 1):
            ranks[order[k]] = (i + j) / 2.0 + 1.0
        t = j - i + 1
        ties += t ** 3 - t
        i = j + 1
    n = len(d)
    w_plus = sum(r for r, x in zip(ranks, d) if x > 0)
    mean = n * (n + 1) / 4.0
    var = n * (n + 1) * (2 * n + 1) / 24.0 - ties / 48.0
    if var <= 0:
        return math.nan
    z = (w_plus - mean) / math.sqrt(var)
    return math.erfc(abs(z) / math.sqrt(2.0))


def paired(reference_runs, runs, metric, number, name):
    """The paired comparison of `runs` against `reference_runs` on `metric` (a dict or nan
    fields when no seed pairs): pairs, mean difference (runs − reference), its interval, p, and
    the successes of each on the paired seeds."""
    by_seed = {r["seed"]: r for r in reference_runs}
    diffs, both = [], 0
    wins_ref = wins = 0
    for r in runs:
        ref = by_seed.get(r["seed"])
        if ref is None:
            continue
        both += 1
        wins_ref += ref["status"] == "completed"
        wins += r["status"] == "completed"
        a, b = number(ref.get(metric, "")), number(r.get(metric, ""))
        if math.isfinite(a) and math.isfinite(b):
            diffs.append(b - a)
    mean = sum(diffs) / len(diffs) if diffs else math.nan
    lo, hi = bootstrap_ci(diffs, name)
    return {"seeds": both, "pairs": len(diffs), "mean_difference": mean, "ci_low": lo,
            "ci_high": hi, "p_value": signed_rank_p(diffs) if len(diffs) >= 2 else math.nan,
            "completed": wins, "reference_completed": wins_ref}
