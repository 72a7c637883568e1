"""Before / on / after windows and the sign-flip test against flat ground, on synthetic
tracks with known windows and known differences.

The synthetic wave (`synthetic_gait.wave_gait`: 20 legs, period 0.38 s, every neighbour
lag 4/38, stance half the period, the body at 10 mm/s) has exact answers: wave number
(a) 19·4/38 = 2.0, support duty·N = 10 legs, R = 1 in every body cycle, and its body
points move at a known speed, so the windows over an obstacle are known to the
recording step. The test's tracks are built by hand with piecewise-constant gaits, so
each window's metric and each paired difference is known exactly.
"""

import itertools
import math

import numpy as np
import pandas as pd
import pytest

from analysis.synthetic_gait import SEGMENT, T_TO_C, wave_gait
from centipede.analysis.obstacle_windows import (
    MIN_LAG_WINDOW,
    GaitTracks,
    Windows,
    contrast_tests,
    gait_tracks,
    holm,
    lag_window_check,
    obstacle_windows,
    run_windows,
    sign_flip_p,
    window_metrics,
    window_rows,
)
from centipede.analysis.samples import body_samples

DT = 0.01
#: wave_gait's default follow-the-leader speed: one segment per lag of 4 ticks (m/s).
SPEED = SEGMENT / (4 * DT)


def _with_obstacle(tables, x_start, x_end):
    """The run with a block over [x_start, x_end] (m) in its layout."""
    layout = [
        {"name": "ground_1", "x_start": -0.2, "x_end": x_start, "top": 0.0},
        {"name": "block_1", "x_start": x_start, "x_end": x_end, "top": 1e-3},
        {"name": "ground_2", "x_start": x_end, "x_end": 2.0, "top": 0.0},
    ]
    fields = {f: getattr(tables, f) for f in tables.__dataclass_fields__}
    fields["manifest"] = {**tables.manifest, "terrain_layout": layout}
    return type(tables)(**fields)


def test_windows_from_the_body_over_the_obstacle():
    """The head T_1 is at SPEED·t + T_TO_C, the tail T_21 at SPEED·t − 19·SEGMENT −
    T_TO_C (wave_gait's body): over [150.5, 160.5] mm (ends half a sample's travel
    off the grid) the first sample with a point over it is the head's arrival (1.49 s),
    the last the tail's departure (2.38 s), and before and after have the on window's
    length, 0.9 s."""
    tables = _with_obstacle(wave_gait(n_ticks=4001), 0.1505, 0.1605)
    w = run_windows(tables)
    t_on = math.ceil((0.1505 - T_TO_C) / SPEED / DT) * DT
    t_last = math.floor((0.1605 + 19 * SEGMENT + T_TO_C) / SPEED / DT) * DT
    assert (t_on, t_last) == pytest.approx((1.49, 2.38))
    assert w.on == pytest.approx((t_on, t_last + DT))
    length = w.on[1] - w.on[0]
    assert w.before == pytest.approx((t_on - length, t_on))
    assert w.after == pytest.approx((w.on[1], w.on[1] + length))


def test_windows_are_clipped_to_the_recording_and_after_is_empty_on_the_obstacle():
    """An obstacle from 14 mm to 1.9 m, reached at 0.12 s: before starts at the first
    sample (0 s); the run ends (19.01 s, the tail at 1.82 m) with the body still over
    the obstacle, so on lasts to the end of the recording and there is no after window;
    a run without an obstacle, or whose body never reaches it, has no windows."""
    tables = wave_gait(n_ticks=1901)
    body = body_samples(tables.body, 20)
    w = obstacle_windows([{"name": "block", "x_start": 0.014, "x_end": 1.9}], body, DT)
    assert w.before == pytest.approx((0.0, w.on[0]))
    assert w.after is None
    assert w.on[1] == pytest.approx(19.01)
    assert obstacle_windows([{"name": "ground", "x_start": -0.2, "x_end": 2.0}], body, DT) is None
    assert obstacle_windows([{"name": "block", "x_start": 1.95, "x_end": 1.98}], body, DT) is None


def test_window_metrics_of_the_synthetic_wave_are_its_known_values():
    """Over ten periods (ticks 380–759): (a) = 19·4/38 = 2 waves, support 10 legs
    (stance half the period), R = 1, spacing one stride 0.38 s · 0.1 m/s = 38 mm
    (every foot on a shared foothold); (a) is undefined below `MIN_LAG_WINDOW`."""
    tracks = gait_tracks(wave_gait())
    m = window_metrics(tracks, (3.795, 7.595))
    assert m["wave_number_lags"] == pytest.approx(2.0, abs=1e-9)
    assert m["support_legs"] == pytest.approx(10.0)
    assert m["order_parameter"] == pytest.approx(1.0)
    assert m["foothold_spacing"] == pytest.approx(0.38 * SPEED, rel=1e-6)
    short = window_metrics(tracks, (4.0, 4.0 + MIN_LAG_WINDOW / 2))
    assert math.isnan(short["wave_number_lags"])
    assert short["support_legs"] == pytest.approx(10.0, abs=1.0)
    assert all(math.isnan(v) for v in window_metrics(tracks, None).values())
    beyond = window_metrics(tracks, (18.0, 20.0))  # the recording ends at 19.01 s
    assert all(math.isnan(v) for v in beyond.values())


def _tracks(lag, support, t_end=10.0, period=0.4, n_legs=5, groups=None):
    """Hand-made tracks at 10 ms: neighbour ``lag`` (cycles) and ``support`` legs as
    functions of time (s), R_k from the lags; spacing 18 mm before 3 s and 16 mm
    after, wave count (b) ``groups`` (default 2)."""
    t = np.arange(0.0, t_end, DT)
    starts = np.arange(0.0, t_end - period, period)
    cycles = pd.DataFrame(
        [
            {"leg": leg, "t": s, "period": period, "lag": lag(s) % 1.0}
            for leg in range(1, n_legs + 1)
            for s in starts
        ]
    )
    cycles.loc[cycles["leg"] == n_legs, "lag"] = np.nan
    spacing = np.where(t < 3.0, 0.018, 0.016)
    return GaitTracks(
        t=t,
        groups=np.full(t.size, 2.0) if groups is None else groups(t),
        support=np.array([support(x) for x in t]),
        spacing=spacing,
        spacing_row=np.arange(t.size),
        cycles=cycles,
        order_start=starts,
        order=np.ones(starts.size),
        period=period,
        n_legs=n_legs,
        t_end=t_end,
    )


WINDOWS = Windows(before=(1.0, 3.0), on=(3.0, 5.0), after=(5.0, 7.0))


def test_window_rows_measure_each_window_on_both_runs():
    """Lag 0.2 before 3 s and 0.25 from then: (a) = 4·0.2 = 0.8 and 4·0.25 = 1.0
    waves; support 6 legs except 5 during [3, 5) s; spacing 18 mm before 3 s, 16 mm
    after; the flat run keeps 0.2 and 6 legs throughout."""
    obstacle = _tracks(lambda s: 0.2 if s < 3.0 else 0.25, lambda x: 5 if 3.0 <= x < 5.0 else 6)
    flat = _tracks(lambda s: 0.2, lambda x: 6)
    rows = window_rows(WINDOWS, obstacle, flat).set_index("window")
    assert rows.loc["before", "wave_number_lags"] == pytest.approx(0.8)
    assert rows.loc["on", "wave_number_lags"] == pytest.approx(1.0)
    assert rows.loc["on", "flat_wave_number_lags"] == pytest.approx(0.8)
    assert rows.loc["on", "support_legs"] == pytest.approx(5.0)
    assert rows.loc["after", "support_legs"] == pytest.approx(6.0)
    assert rows.loc["before", "foothold_spacing"] == pytest.approx(0.018)
    assert rows.loc["on", "flat_foothold_spacing"] == pytest.approx(0.016)
    none = window_rows(Windows(before=None, on=(3.0, 5.0), after=None), obstacle, flat)
    assert none.set_index("window")["support_legs"].isna().tolist() == [True, False, True]


def _per_seed(shift_on, transient=0.0, offset=0.0, seeds=10):
    """Ten seeds: flat ground with a seed-specific level and a start-up transient
    (``transient`` more support legs before 2 s), the obstacle run the same plus
    ``offset`` everywhere and ``shift_on(seed)`` legs during the on window."""
    rows = []
    for s in range(seeds):
        level = 5.5 + 0.1 * s

        def flat_support(x, level=level):
            return level + (transient if x < 2.0 else 0.0)

        def obstacle_support(x, s=s, flat_support=flat_support):
            return flat_support(x) + offset + (shift_on(s) if 3.0 <= x < 5.0 else 0.0)

        obstacle = _tracks(lambda t: 0.2, obstacle_support)
        flat = _tracks(lambda t: 0.2, flat_support)
        rows.append(window_rows(WINDOWS, obstacle, flat).assign(seed=s))
    return pd.concat(rows, ignore_index=True)


def _row(tests, metric, contrast):
    return tests.set_index(["metric", "contrast"]).loc[(metric, contrast)]


def test_a_change_on_the_obstacle_beyond_flat_fluctuation_is_found():
    """One support leg fewer on the obstacle on every seed: the paired difference is
    −1 leg exactly, every seed the same sign, p = 2/2¹⁰ (the exact test's smallest
    two-sided p); after − before is 0 (the gait came back)."""
    tests = contrast_tests(_per_seed(lambda s: -1.0))
    on = _row(tests, "support_legs", "on − before")
    assert on["difference"] == pytest.approx(-1.0)
    assert on["seeds"] == 10 and on["undefined"] == 0
    assert on["p"] == pytest.approx(2 / 1024)
    after = _row(tests, "support_legs", "after − before")
    assert after["difference"] == pytest.approx(0.0, abs=1e-12)
    assert after["p"] == pytest.approx(1.0)


def test_flat_grounds_own_fluctuation_at_the_same_times_is_not_a_change():
    """A start-up transient (+0.5 legs before 2 s, inside the before window [1, 3) s)
    and a seed-level offset (+0.3 legs all run) are in both the obstacle's contrast
    (on − before = −0.25) and, at the same times, in flat ground's, except the offset,
    which cancels in each contrast: the paired difference is 0 and p = 1. A naive test
    of the obstacle's own contrast would call the transient an effect of the obstacle."""
    tests = contrast_tests(_per_seed(lambda s: 0.0, transient=0.5, offset=0.3))
    on = _row(tests, "support_legs", "on − before")
    assert on["obstacle"] == pytest.approx(-0.25)
    assert on["flat"] == pytest.approx(-0.25)
    assert on["difference"] == pytest.approx(0.0, abs=1e-12)
    assert on["p"] == pytest.approx(1.0)


def test_a_change_on_some_seeds_only_has_a_larger_p():
    """−1 leg on five seeds, +1 on five: the mean difference is 0 and p = 1; −1 on
    seeds 0–7 and +0.5 on 8–9: mean −0.7, and p is the exact share of the 1024 sign
    patterns whose |Σ| reaches 7: per overall sign, the eight 1s alike with the two 0.5s
    any way (4 patterns: 9, 8, 8, 7) or one 1 flipped and the 0.5s with the rest (8
    patterns: 7), so 24 of 1024 = 0.0234."""
    mixed = contrast_tests(_per_seed(lambda s: -1.0 if s < 5 else 1.0))
    assert _row(mixed, "support_legs", "on − before")["p"] == pytest.approx(1.0)
    most = contrast_tests(_per_seed(lambda s: -1.0 if s < 8 else 0.5))
    row = _row(most, "support_legs", "on − before")
    assert row["difference"] == pytest.approx(-0.7)
    assert row["p"] == pytest.approx(24 / 1024)


def test_sign_flip_p_is_the_share_of_sign_patterns_at_least_as_extreme():
    """Against a direct enumeration of all 2⁶ sign patterns of six values."""
    d = np.array([0.3, -0.1, 0.25, 0.4, 0.05, -0.2])
    patterns = np.array(list(itertools.product((1, -1), repeat=d.size)))
    means = np.abs(patterns @ d) / d.size
    expected = float((means >= abs(d.mean()) - 1e-12).mean())
    assert sign_flip_p(d) == pytest.approx(expected)
    assert sign_flip_p(np.array([np.nan, 1.0, 1.0])) == pytest.approx(0.5)
    assert math.isnan(sign_flip_p(np.array([np.nan])))
    assert sign_flip_p(np.zeros(5)) == 1.0
    assert sign_flip_p(np.array([0.4, np.nan])) == 1.0  # one value: both signs as extreme


def test_holm_adjusts_step_down_and_keeps_undefined_values_out():
    """Holm 1979 on (0.01, 0.04, 0.03, NaN): sorted 0.01·3, max(0.03·2, 0.03),
    max(0.04·1, 0.06) = (0.03, 0.06, 0.06)."""
    out = holm(np.array([0.01, 0.04, 0.03, np.nan]))
    assert out[:3] == pytest.approx([0.03, 0.06, 0.06])
    assert math.isnan(out[3])


def test_lag_window_check_on_the_synthetic_wave():
    """Every window of two periods (0.76 s) holds a cycle of every pair and gives the
    wave's 2 waves exactly (error 0 against the last half); a window shorter than one
    period (0.3 s) leaves a pair without a cycle in some windows."""
    tracks = gait_tracks(wave_gait())
    check = lag_window_check(tracks, (0.3, 0.76), 0.1, 1.0).groupby("length")
    long, short = check.get_group(0.76), check.get_group(0.3)
    assert np.isfinite(long["error"]).all()
    assert np.abs(long["error"]).max() < 1e-9
    assert np.isnan(short["wave_number_lags"]).any()
