"""Exact wave numbers on hand-made lags and stance patterns (issue 15, mutants).

Lags are picked so each sum is exact to rounding (1e-12): quarters, tenths, and
circular means of two lags symmetric about their mean.
"""

import math

import numpy as np
import pandas as pd
import pytest

from centipede.analysis.waves import (
    lag_branch,
    pair_lags,
    retrograde_lag_fraction,
    spectral_wave_number,
    swing_groups,
    wave_direction,
    wave_number_from_pair_lags,
    windowed_wave_number_from_lags,
    wrap,
)


def test_pair_lags_are_circular_means_per_pair():
    """Four legs: pair 1 at 0.1 and 0.3 (mean 0.2), pair 2 at 0.6 and 0.8 (0.7, kept in
    [0, 1)), pair 3 only NaN (no lag); legs 0 and 4 are no pair of a four-leg body. A
    cycle whose stance is unknown (NaN) still has its lag."""
    cycles = pd.DataFrame(
        {
            "leg": [1, 1, 2, 2, 3, 0, 4],
            "lag": [0.1, 0.3, 0.6, 0.8, math.nan, 0.5, 0.5],
            "stance": [0.1, math.nan, 0.1, 0.1, 0.1, 0.1, 0.1],
        }
    )
    got = pair_lags(cycles, 4)
    assert got[:2] == pytest.approx([0.2, 0.7], abs=1e-12) and math.isnan(got[2])
    assert pair_lags(cycles, 1).size == 0 and pair_lags(cycles, 0).size == 0


def test_wrap_onto_a_branch():
    lags = np.array([0.6, -0.7, 0.25, 0.75])
    assert wrap(lags, 0.0) == pytest.approx([-0.4, 0.3, 0.25, -0.25], abs=1e-12)
    assert wrap(lags, 0.25) == pytest.approx([0.6, 0.3, 0.25, -0.25], abs=1e-12)
    assert wrap(lags, -0.25) == pytest.approx([-0.4, -0.7, -0.75, -0.25], abs=1e-12)


def test_lag_branch_at_half_a_wave_either_way():
    """Σ on [−½, ½) of exactly ±½ wave picks the retrograde / direct branch; 0.4 none."""
    assert lag_branch(np.array([0.25, 0.25])) == 0.25
    assert lag_branch(np.array([0.75, 0.75])) == -0.25
    assert lag_branch(np.array([0.2, 0.2])) == 0.0
    assert lag_branch(np.array([0.8, 0.8])) == 0.0


def test_wave_number_keeps_a_lag_past_a_half_on_the_wave_s_branch():
    """0.55 then four 0.3: on [−½, ½) Σ = −0.45 + 1.2 = 0.75, retrograde, so 0.55 is
    summed as 0.55: 1.75 waves. Mirrored (0.45, four 0.7): −1.75."""
    assert wave_number_from_pair_lags(np.array([0.55, 0.3, 0.3, 0.3, 0.3])) == pytest.approx(
        1.75, abs=1e-12
    )
    assert wave_number_from_pair_lags(np.array([0.45, 0.7, 0.7, 0.7, 0.7])) == pytest.approx(
        -1.75, abs=1e-12
    )
    assert wave_number_from_pair_lags(np.array([0.1, 0.1])) == pytest.approx(0.2, abs=1e-12)
    assert math.isnan(wave_number_from_pair_lags(np.zeros(0)))
    assert math.isnan(wave_number_from_pair_lags(np.array([0.1, math.nan])))


def test_wave_direction_from_half_a_wave_on():
    assert wave_direction(0.5) == "retrograde" and wave_direction(-0.5) == "direct"
    assert wave_direction(0.49) is None and wave_direction(-0.49) is None
    assert wave_direction(math.nan) is None and wave_direction(math.inf) is None


def test_retrograde_lag_fraction_is_over_the_open_half_cycle():
    cycles = pd.DataFrame({"lag": [0.0, 0.25, 0.5, 0.75, math.nan]})
    assert retrograde_lag_fraction(cycles) == 0.25
    assert math.isnan(retrograde_lag_fraction(pd.DataFrame({"lag": [math.nan]})))


def test_swing_groups_of_hand_made_patterns():
    """Five legs (True = stance). Swing at legs 2–3 and 5: boundaries 1|2, 3|4, 4|5 →
    1.5 waves, two groups. Swing at leg 1 only: one boundary (½), one group (at the
    head). All stance: 0, 0. All swing: no boundary, one group."""
    stance = np.array(
        [
            [True, False, False, True, False],
            [False, True, True, True, True],
            [True] * 5,
            [False] * 5,
        ]
    )
    waves, groups = swing_groups(stance)
    assert waves.tolist() == [1.5, 0.5, 0.0, 0.0]
    assert groups.tolist() == [2, 1, 0, 1] and groups.dtype == np.int64
    none_w, none_g = swing_groups(np.zeros((2, 0), bool))
    assert none_w.tolist() == [0.0, 0.0] and none_g.tolist() == [0, 0]


def test_spectral_peak_of_alternating_legs():
    """Eight legs alternating stance/swing: s_i − mean = ±½ = ½·(−1)^i, whose transform
    at f = ½ cycle per leg sums eight aligned terms (|·| = 4, the most any f can reach),
    so f = ½ and the wave number is ½·7 = 3.5. Row-wise mean: a uniform row beside it
    stays undefined. Two legs in opposite states: f = ½ (power 1 there, 0 at f = 0), half
    a wave over the one gap; one sample is enough."""
    alternating = np.array([True, False] * 4)
    stance = np.array([alternating, ~alternating, np.ones(8, bool)])
    got = spectral_wave_number(stance)
    assert got[:2].tolist() == [3.5, 3.5] and math.isnan(got[2])
    assert spectral_wave_number(np.zeros((0, 8), bool)).size == 0
    assert spectral_wave_number(np.array([[True, False]])).tolist() == [0.5]
    assert np.isnan(spectral_wave_number(np.ones((2, 1), bool))).all()


def _pair_cycles() -> pd.DataFrame:
    """Three legs. Pair 1 starts at 0, 1, 2, 3 s (lags 0.2, 0.2, 0.4, 0.6); pair 2 at
    0.5, 1.5, 2.5 s (0.1, 0.3, 0.3) and a cycle without a lag at 1.2 s; leg 3 (the
    last) has no pair; one cycle's stance is unknown (NaN), its lag counts."""
    return pd.DataFrame(
        {
            "leg": [1, 1, 1, 1, 2, 2, 2, 2, 3],
            "t": [0.0, 1.0, 2.0, 3.0, 0.5, 1.2, 1.5, 2.5, 1.0],
            "lag": [0.2, 0.2, 0.4, 0.6, 0.1, math.nan, 0.3, 0.3, 0.9],
            "stance": [0.1, 0.1, math.nan, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1],
        }
    )


def test_windowed_lags_over_half_open_windows():
    """1 s windows [t − ½, t + ½): at 1 s, pair 1's 0.2 and pair 2's 0.1 (1.5 s is
    out): 0.3; at 2 s, 0.4 + 0.3 = 0.7; at 0 s pair 2 has no cycle: NaN; at 3 s
    0.6 + 0.3, 0.6 taken as −0.4 on [−½, ½) (|−0.1| = 0.1) and as 0.6 on [−¼, ¾)
    (0.9); at 2.1 s, pair 2's start at 2.5 s is still in (0.7). A 2 s window at 1.5 s:
    circular means 0.3 (0.2, 0.4) and 0.2 (0.1, 0.3). Two legs: pair 1 alone."""
    c, t = _pair_cycles(), np.array([1.0, 2.0, 0.0, 3.0, 2.1])
    got = windowed_wave_number_from_lags(c, 3, t, 1.0, 0.0)
    assert got[[0, 1, 3, 4]] == pytest.approx([0.3, 0.7, 0.1, 0.7], abs=1e-12)
    two = windowed_wave_number_from_lags(c, 2, np.array([1.0, 2.0]), 1.0, 0.0)
    assert two == pytest.approx([0.2, 0.4], abs=1e-12)
    assert math.isnan(got[2])
    retro = windowed_wave_number_from_lags(c, 3, t[:4], 1.0, 0.25)
    assert retro[[0, 1, 3]] == pytest.approx([0.3, 0.7, 0.9], abs=1e-12)
    wide = windowed_wave_number_from_lags(c, 3, np.array([1.5]), 2.0, 0.0)
    assert wide == pytest.approx([0.5], abs=1e-12)


def test_windowed_lags_undefined_without_a_pair():
    c = _pair_cycles()
    assert np.isnan(windowed_wave_number_from_lags(c[c["leg"] != 2], 3, np.ones(2), 1.0, 0.0)).all()
    assert np.isnan(windowed_wave_number_from_lags(c, 1, np.ones(2), 1.0, 0.0)).all()
