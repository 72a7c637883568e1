"""Exact values of the order parameter, its null and its persistence on hand-made
cycles (issue 15, mutants).

Lags are chosen on the circle so that R is known without computing: three equal lags
give R = 1, two opposite lags R = 0, lags 0 and ⅓ (120° apart) R = |1 + e^{2πi/3}|/2
= ½; 1e-12 absorbs the rounding of exp(2πi·lag).
"""

import math

import numpy as np
import pandas as pd
import pytest

import centipede.analysis.order as order_module
from centipede.analysis.order import (
    CycleOrder,
    StrokeGeometry,
    convergence_cycle,
    cycle_order,
    initial_state_lags,
    null_quantile,
    order_series,
    persistence,
    runs,
    steady_order_cycle,
)

#: Every null draw has lags 0, ⅓, ⅔ on the three pairs: R = 0 over all three, ½ over
#: any two, 1 over one — whatever subset the generator picks.
THIRDS = np.tile([0.0, 1 / 3, 2 / 3], (50, 1))


def _cycles() -> pd.DataFrame:
    """Four legs (pairs 1–3), cycles of 1 s from 0.5 s. Cycle 0: pairs 1–3 at lag ¼
    (R = 1, m = 3). Cycle 1: lags 0 and ½ (R = 0, m = 2), pair 1's starting exactly at
    the cycle's start. Cycle 2: pair 1 twice at opposite lags (no circular mean) and
    pair 3 once: m = 1 < 3/2, undefined. Left out: a step before the first cycle, one
    at the end of the last, legs 0 and 4 (no pair on a four-leg body), a NaN lag. A step
    whose stance is unknown (NaN, a damaged table) still has its lag."""
    rows = [
        (0.5, 1, 0.25),
        (0.75, 2, 0.25),
        (1.25, 3, 0.25),
        (1.5, 1, 0.0),
        (2.0, 2, 0.5),
        (2.5, 1, 0.125),
        (2.75, 1, 0.625),
        (3.0, 3, 0.0),
        (0.25, 1, 0.0),
        (3.5, 2, 0.0),
        (1.75, 0, 0.0),
        (1.75, 4, 0.0),
        (2.0, 3, math.nan),
    ]
    cycles = pd.DataFrame(rows, columns=["t", "leg", "lag"])
    cycles["stance"] = 0.1
    cycles.loc[1, "stance"] = math.nan
    return cycles


def test_cycle_order_of_hand_made_cycles():
    co = cycle_order(_cycles(), 4, 0.5, 3.5, 1.0, THIRDS, np.random.default_rng(0))
    assert co.period == 1.0
    assert co.start.tolist() == [0.5, 1.5, 2.5]
    assert co.lags.tolist() == [3, 2, 1]
    assert co.order[:2] == pytest.approx([1.0, 0.0], abs=1e-12) and math.isnan(co.order[2])
    assert co.threshold[:2] == pytest.approx([0.0, 0.5], abs=1e-12)
    assert math.isnan(co.threshold[2])
    assert co.ordered.tolist() == [True, False, False]


def test_a_cycle_must_end_by_the_last_time():
    """t_last 3.49 s: the third cycle [2.5, 3.5) is not complete; 3.5 − 1e-12 counts
    as 3.5 (the 1e-9 rounding guard)."""
    rng = np.random.default_rng(0)
    assert cycle_order(_cycles(), 4, 0.5, 3.49, 1.0, THIRDS, rng).start.tolist() == [0.5, 1.5]
    assert cycle_order(_cycles(), 4, 0.5, 3.5 - 1e-12, 1.0, THIRDS, rng).start.size == 3
    assert cycle_order(_cycles(), 4, 0.5, 0.4, 1.0, THIRDS, rng).start.size == 0


@pytest.mark.parametrize("period, n_legs", [(math.nan, 4), (0.0, 4), (-1.0, 4), (1.0, 1)])
def test_no_cycles_without_a_period_or_a_pair(period, n_legs):
    co = cycle_order(_cycles(), n_legs, 0.5, 3.5, period, THIRDS, np.random.default_rng(0))
    assert co.period is period
    assert co.start.size == co.order.size == co.threshold.size == 0
    assert co.lags.dtype.kind == "i" and co.ordered.dtype == bool


def test_null_quantile_over_all_or_some_lags():
    """THIRDS: R = 0 over the three pairs, ½ over two, 1 over one. One draw at
    R = 1 and one at R = 0 over all pairs: the 99 % quantile (linear) is 0.99, the
    median 0.5."""
    rng = np.random.default_rng(0)
    assert null_quantile(THIRDS, 3, rng) == pytest.approx(0.0, abs=1e-12)
    assert null_quantile(THIRDS, 2, rng) == pytest.approx(0.5, abs=1e-12)
    assert null_quantile(THIRDS, 1, rng) == pytest.approx(1.0, abs=1e-12)
    mixed = np.vstack([np.zeros((1, 3)), THIRDS[:1]])
    assert null_quantile(mixed, 3, rng) == pytest.approx(0.99, abs=1e-12)
    assert null_quantile(mixed, 3, rng, q=0.5) == pytest.approx(0.5, abs=1e-12)
    # two of each draw's lags: R = 1 (first draw) and ½ (second, whichever two)
    assert null_quantile(mixed, 2, rng, q=0.5) == pytest.approx(0.75, abs=1e-12)


def test_initial_state_read_as_phases(monkeypatch):
    """Stroke x_PEP = 10 mm, x_AEP = 30 mm, D = ¼. Leg 1 in stance at the AEP: ψ = 0;
    leg 2 in swing midway (x = 10 mm): ψ = ¼ + ¾·(10 + 10)/40 = ⅝; leg 3 in stance
    midway: ψ = ¼·(30 − 10)/40 = ⅛. Lags (ψ_i − ψ_i+1) mod 1: ⅜ and ½."""
    calls = []

    def feet(rng, draws, n_legs, x_pep, x_aep, spacing):
        calls.append((draws, n_legs, x_pep, x_aep, spacing))
        return np.array([[0.03, 0.01, 0.01]])

    class Rng:
        def integers(self, low, high, size):
            assert (low, high, size) == (0, 2, (1, 3))
            return np.array([[0, 1, 0]])  # 0: stance

    monkeypatch.setattr(order_module, "sample_foot_positions_many", feet)
    geometry = StrokeGeometry(x_pep=0.01, x_aep=0.03, spacing=0.007, duty=0.25)
    lags = initial_state_lags(Rng(), 3, geometry, draws=1)  # type: ignore[arg-type]
    assert lags.tolist() == [pytest.approx([0.375, 0.5], abs=1e-15)]
    assert calls == [(1, 3, 0.01, 0.03, 0.007)]


def test_initial_state_lags_of_the_real_sampler_are_phases_in_a_cycle():
    g = StrokeGeometry(x_pep=0.01, x_aep=0.03, spacing=0.007, duty=0.3)
    lags = initial_state_lags(np.random.default_rng(3), 6, g, draws=200)
    assert lags.shape == (200, 5) and lags.min() >= 0.0 and lags.max() < 1.0


def test_runs_and_the_first_confirmed_run():
    assert runs(np.array([False, True, True, False, True])) == [(1, 3), (4, 5)]
    assert runs(np.ones(3, bool)) == [(0, 3)] and runs(np.zeros(0, bool)) == []
    ordered = np.array([True, True, False, True, True, True])
    assert convergence_cycle(ordered) == 3
    assert convergence_cycle(ordered, confirm=2) == 0
    assert convergence_cycle(ordered, confirm=4) is None


def _order(values, ordered, period=0.5) -> CycleOrder:
    values = np.asarray(values, dtype=float)
    n = values.size
    return CycleOrder(
        period,
        period * np.arange(n),
        values,
        np.full(n, 3),
        np.full(n, 0.5),
        np.asarray(ordered, dtype=bool),
    )


def test_persistence_counts_lapses_and_drops_the_undefined_end():
    """Ordered, undefined, not ordered, ordered ×2, then two undefined cycles (cut by
    the recording's end, left out). From cycle 0: one lapse of two cycles (1 s at
    0.5 s a cycle), 3 of the 4 defined cycles ordered; from cycle 1: the lapse of two
    cycles, 2 of 3; from cycle 5: nothing defined."""
    o = _order([1, math.nan, 0.2, 1, 1, math.nan, math.nan], [1, 0, 0, 1, 1, 0, 0])
    p = persistence(o, 0)
    assert (p.fraction, p.lapses, p.longest_lapse) == (0.75, 1, 1.0)
    p = persistence(o, 1)
    assert p.fraction == pytest.approx(2 / 3) and p.lapses == 1 and p.longest_lapse == 1.0
    p = persistence(o, 5)
    assert math.isnan(p.fraction) and p.lapses == 0 and p.longest_lapse == 0.0
    two = persistence(_order([0.2, 1, 0.2, 0.2, 1], [0, 1, 0, 0, 1]), 0)
    assert (two.fraction, two.lapses, two.longest_lapse) == (0.4, 2, 1.0)


def test_steady_order_cycle_against_the_window_s_lower_quantile():
    """Cycles from window_start (cycle 5, included) on: R 0.5, 0.86, 0.9, 0.9; their 5 %
    quantile (linear) 0.5 + 0.15·0.36 = 0.554, which cycles 1–3 (0.9, 0.9, 0.7) reach:
    the answer is 1. Without cycle 5 the floor is 0.864, which cycles 3 and 6 miss:
    no three in a row (None). An undefined cycle never reaches a floor."""
    o = _order([0.1, 0.9, 0.9, 0.7, math.nan, 0.5, 0.86, 0.9, 0.9], [0] * 9, period=1.0)
    assert steady_order_cycle(o, 5.0) == 1
    assert steady_order_cycle(o, 5.5) is None
    assert steady_order_cycle(o, 100.0) is None
    gap = _order([0.9, math.nan, 0.9, 0.9, math.nan, 0.9], [0] * 6, period=1.0)
    assert steady_order_cycle(gap, 0.0) is None


def test_order_series_reads_the_cycle_of_each_sample():
    o = CycleOrder(
        1.0,
        np.array([0.5, 1.5, 2.5]),
        np.array([1.0, 0.0, 0.5]),
        np.array([3, 2, 2]),
        np.array([0.0, 0.5, math.nan]),
        np.array([True, False, False]),
    )
    got = order_series(o, np.array([0.0, 0.5, 1.49, 1.5 - 1e-12, 2.9, 3.5]))
    assert np.array_equal(got, [math.nan, 1.0, 1.0, 0.0, 0.5, math.nan], equal_nan=True)
    # cycles of 0.5 s from 0.25 s: 0.5 s is in the first, 0.8 s in the second
    half = _order([1.0, 0.0], [1, 0])
    half = CycleOrder(
        0.5, np.array([0.25, 0.75]), half.order, half.lags, half.threshold, half.ordered
    )
    assert order_series(half, np.array([0.5, 0.8, 1.3])).tolist()[:2] == [1.0, 0.0]
    empty = _order([], [])
    assert np.isnan(order_series(empty, np.array([0.0, 1.0]))).all()


def test_cycle_order_scales_with_the_period():
    """The same steps at half the times, cycles of 0.5 s from 0.25 s: the same R."""
    cycles = _cycles()
    cycles["t"] *= 0.5
    co = cycle_order(cycles, 4, 0.25, 1.75, 0.5, THIRDS, np.random.default_rng(0))
    assert co.start.tolist() == [0.25, 0.75, 1.25] and co.lags.tolist() == [3, 2, 1]
    assert co.ordered.tolist() == [True, False, False]


def test_two_legs_have_one_pair_and_an_order_equal_to_the_null_is_not_ordered():
    """One pair: a cycle with its lag is defined (m = 1 ≥ max(½, 1)), R = 1. A null
    whose every draw has lag 0 has R = 1 exactly, and so has a cycle at lag 0: R equal
    to the 99 % quantile is not above it. Lag ¼ with a null of lag ¼ differs from 1 by
    rounding only, so the exact case is the one at lag 0. The third cycle has no step:
    m = 0, R undefined (and no 0/0 computed)."""
    cycles = pd.DataFrame({"t": [0.0, 1.0], "leg": [1, 1], "lag": [0.0, 0.0]})
    co = cycle_order(cycles, 2, 0.0, 3.0, 1.0, np.zeros((10, 1)), np.random.default_rng(0))
    assert co.order[:2].tolist() == [1.0, 1.0] and math.isnan(co.order[2])
    assert co.lags.tolist() == [1, 1, 0]
    assert co.threshold[:2].tolist() == [1.0, 1.0] and math.isnan(co.threshold[2])
    assert co.ordered.tolist() == [False, False, False]


def test_steady_order_at_the_floor_counts_and_undefined_never_does():
    """R all 0.9 in the window: the floor is 0.9 and a cycle at it reaches it (0).
    R all 0 with one undefined cycle: the floor is 0, the undefined cycle is below it,
    so no three in a row."""
    assert steady_order_cycle(_order([0.9] * 4, [0] * 4, period=1.0), 0.0) == 0
    zeros = _order([0.0, math.nan, 0.0, 0.0], [0] * 4, period=1.0)
    assert steady_order_cycle(zeros, 0.0) is None
