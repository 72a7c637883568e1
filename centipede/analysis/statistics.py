"""Statistics over repeated runs (seeds) of one condition, and between two conditions.

- `wilson`: the 95 % Wilson score interval of a success rate k/n; it stays inside
  [0, 1] and is not empty at k = 0 or k = n (3/3 is [0.44, 1]);
- `mean_interval`: the mean and its 95 % Student-t interval, mean ± t(0.975, n−1)·s/√n;
- `bootstrap_interval`: the mean over seeds and its 95 % percentile-bootstrap interval
  (`scipy.stats.bootstrap`, 9999 resamples drawn from a generator seeded by the
  caller): no assumption of normality for metrics bounded or skewed across seeds
  (convergence times near 0, fractions near 1). Percentile rather than BCa: BCa needs
  its jackknife to vary, and with a few seeds of equal values it does not;
- `power_law_exponent`: the exponent α of y ∝ x^α (least squares on log–log) over
  runs, with its 95 % percentile-bootstrap interval resampling the runs (x, y paired):
  α = 1 is proportion (the wave number against the body length);
- `fisher_exact`: the two-sided Fisher exact test of two success rates (an ablation
  against the full controller), exact at any number of seeds (`scipy.stats`, already a
  dependency of the project for the Student-t interval).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

#: Two-sided 95 % normal quantile (Wilson interval).
Z95 = 1.959963984540054
#: Resamples of the bootstrap: the 2.5 % and 97.5 % points from ≈ 250 resamples each.
BOOTSTRAP_RESAMPLES = 9999


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion (NaNs for n = 0)."""
    if n == 0:
        return math.nan, math.nan
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    # at k = 0 and k = n the bound is exactly 0 and 1: rounding put it a few ulp inside,
    # on the wrong side of k/n (a negative error bar, which matplotlib refuses)
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return low, high


def _finite(values: np.ndarray) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    return v[np.isfinite(v)]


def mean_interval(values: np.ndarray) -> tuple[float, float, float]:
    """Mean and 95 % Student-t interval of the finite values (NaN interval for n < 2)."""
    v = _finite(values)
    if v.size < 2:
        return (float(v.mean()) if v.size else math.nan), math.nan, math.nan
    mean = float(v.mean())
    half = float(stats.t.ppf(0.975, v.size - 1) * v.std(ddof=1) / math.sqrt(v.size))
    return mean, mean - half, mean + half


def bootstrap_interval(values: np.ndarray, seed: int) -> tuple[float, float, float]:
    """Mean of the finite ``values`` and its 95 % percentile-bootstrap interval (the
    resamples drawn from ``seed``); NaN interval below two values, the value itself
    when all are equal."""
    v = _finite(values)
    if v.size < 2:
        return (float(v.mean()) if v.size else math.nan), math.nan, math.nan
    mean = float(v.mean())
    if np.all(v == v[0]):
        return mean, mean, mean
    result = stats.bootstrap(
        (v,),
        np.mean,
        n_resamples=BOOTSTRAP_RESAMPLES,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    ci = result.confidence_interval
    return mean, float(ci.low), float(ci.high)


def fisher_exact(k1: int, n1: int, k2: int, n2: int) -> float:
    """Two-sided p-value of Fisher's exact test that k1/n1 and k2/n2 are one rate;
    NaN when a group is empty."""
    if n1 == 0 or n2 == 0:
        return math.nan
    table = [[k1, n1 - k1], [k2, n2 - k2]]
    return float(stats.fisher_exact(table, alternative="two-sided").pvalue)


def power_law_exponent(x: np.ndarray, y: np.ndarray, seed: int) -> tuple[float, float, float]:
    """α of y ∝ x^α fitted on (log x, log y) over the pairs with both finite and > 0,
    and its 95 % percentile-bootstrap interval (pairs resampled, ``seed``); NaNs below
    three pairs or when x takes a single value."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    lx, ly = np.log(x[keep]), np.log(y[keep])
    if lx.size < 3 or np.all(lx == lx[0]):
        return math.nan, math.nan, math.nan

    def slope(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
        am = a - a.mean(axis=axis, keepdims=True)
        bm = b - b.mean(axis=axis, keepdims=True)
        return (am * bm).sum(axis=axis) / (am * am).sum(axis=axis)

    alpha = float(slope(lx, ly))
    result = stats.bootstrap(
        (lx, ly),
        slope,
        paired=True,
        vectorized=True,
        n_resamples=BOOTSTRAP_RESAMPLES,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    ci = result.confidence_interval
    return alpha, float(ci.low), float(ci.high)
