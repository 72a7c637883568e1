"""Statistics over seeds: bootstrap intervals and Fisher's exact test, known answers."""

import math

import numpy as np
import pytest

from centipede.analysis.statistics import (
    bootstrap_interval,
    fisher_exact,
    power_law_exponent,
    wilson,
)


def test_fisher_exact_matches_the_hypergeometric_closed_form():
    """10/10 against 0/10: the only tables as extreme are it and its mirror, each of
    probability 1 / C(20, 10) = 1/184756, so p = 2/184756 = 1.0825e-5. 3/3 against 0/3:
    p = 2 / C(6, 3) = 0.1 — three seeds cannot show a difference at 5 %."""
    assert fisher_exact(10, 10, 0, 10) == pytest.approx(2 / math.comb(20, 10), rel=1e-9)
    assert fisher_exact(3, 3, 0, 3) == pytest.approx(0.1, rel=1e-9)
    assert fisher_exact(5, 10, 5, 10) == pytest.approx(1.0)
    assert math.isnan(fisher_exact(1, 0, 1, 2))


def test_bootstrap_interval_is_seeded_and_near_the_normal_interval():
    """100 draws of N(0, 1): the bootstrap 95 % interval of the mean is the mean ±
    1.96·s/√n up to the resampling error (9999 resamples: ≈ 1 % of the half-width
    each end) and the sample's own non-normality; 5 % of the half-width bounds both."""
    v = np.random.default_rng(1).normal(size=100)
    mean, low, high = bootstrap_interval(v, seed=0)
    half = 1.959964 * v.std(ddof=1) / 10
    assert mean == pytest.approx(v.mean())
    assert low == pytest.approx(mean - half, abs=0.05 * half)
    assert high == pytest.approx(mean + half, abs=0.05 * half)
    assert bootstrap_interval(v, seed=0) == (mean, low, high)


def test_bootstrap_edge_cases():
    assert bootstrap_interval(np.array([2.0, 2.0, 2.0]), 0) == (2.0, 2.0, 2.0)
    mean, low, high = bootstrap_interval(np.array([3.0, np.nan]), 0)
    assert mean == 3.0 and math.isnan(low) and math.isnan(high)
    assert all(math.isnan(x) for x in bootstrap_interval(np.array([]), 0))


def test_wilson_is_the_one_the_report_uses():
    from centipede.report import conditions

    assert conditions.wilson is wilson


@pytest.mark.parametrize("n", [1, 3, 7, 10, 30, 49, 100])
def test_wilson_bounds_of_all_and_none_are_exact(n):
    """10/10 once gave a high bound of 1 − 1e-16, below the rate itself: the multirun
    report's error bar came out negative and the grid's aggregation failed."""
    assert wilson(n, n)[1] == 1.0 and wilson(n, n)[0] < 1.0
    assert wilson(0, n)[0] == 0.0 and wilson(0, n)[1] > 0.0
    for k in range(n + 1):
        low, high = wilson(k, n)
        assert low <= k / n <= high


def test_power_law_exponent_of_known_laws():
    """An exact law y = 0.2·x^1.5 gives α = 1.5 to rounding and an interval of width
    ≈ 0 (every resample is on the line). With 3 % log-normal scatter over the n_legs
    study's layout (5 levels × 10 runs, x over a factor 4.4) the estimate is within
    3 standard errors of the true 1 and the bootstrap interval is the normal one,
    α ± 1.96·se, within 15 % of its width (se of the OLS slope 0.0071 here, the
    estimate 2.4 se off; the bootstrap's own error at 9999 resamples and 50 pairs is a
    few %). A constant y
    gives α = 0; fewer than three pairs or a single x, NaN."""
    x = np.repeat([9.0, 14.0, 19.0, 29.0, 40.0], 10)
    a, lo, hi = power_law_exponent(x, 0.2 * x**1.5, seed=0)
    assert a == pytest.approx(1.5, abs=1e-12) and hi - lo < 1e-9
    y = 0.25 * x * np.exp(np.random.default_rng(0).normal(0.0, 0.03, x.size))
    a, lo, hi = power_law_exponent(y=y, x=x, seed=0)
    lx, ly = np.log(x), np.log(y)
    resid = ly - np.polyval(np.polyfit(lx, ly, 1), lx)
    se = np.sqrt((resid**2).sum() / (x.size - 2) / ((lx - lx.mean()) ** 2).sum())
    assert abs(a - 1.0) < 3 * se
    assert hi - lo == pytest.approx(2 * 1.959964 * se, rel=0.15)
    assert lo < a < hi
    assert power_law_exponent(x, y, seed=0) == (a, lo, hi)  # seeded
    a, lo, hi = power_law_exponent(x, np.full(x.size, 3.0), seed=0)
    assert a == 0.0
    assert all(math.isnan(v) for v in power_law_exponent(x[:2], y[:2], seed=0))
    assert all(math.isnan(v) for v in power_law_exponent(np.full(5, 2.0), y[:5], seed=0))
