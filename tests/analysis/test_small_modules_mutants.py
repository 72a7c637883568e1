"""Exact answers of the small analysis modules (convergence, speed, terrain, samples,
statistics) on hand-made inputs, at the bounds each one states (mutation campaign,
docs/testing.md). Inputs are small integers or exact binary fractions, so every result
is compared exactly or to 1e-12 (float rounding of a few operations)."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from analysis.synthetic_gait import empty
from centipede.analysis import compute_metrics
from centipede.analysis.convergence import centred_mean, smoothing_window
from centipede.analysis.gait import leg_statistics, wave_number_from_lags
from centipede.analysis.metrics import read_metrics_series
from centipede.analysis.run_files import TABLE_COLUMNS, load_run
from centipede.analysis.samples import NO_PHASE, body_samples, leg_samples
from centipede.analysis.speed import segment_length, speed_series, window_speed
from centipede.analysis.statistics import bootstrap_interval, fisher_exact, mean_interval, wilson
from centipede.analysis.terrain import absences, pieces_present


def test_smoothing_window_is_ten_step_periods_else_one_second():
    assert smoothing_window(0.375) == 3.75
    for bad in (0.0, -0.5, math.nan, math.inf):
        assert smoothing_window(bad) == 1.0


def test_centred_mean_includes_both_ends_of_the_window_and_skips_nan():
    """|t' − t| ≤ window/2 = 1 s: at t = 1 the samples at 0, 1, 2 (1 and 3 finite)."""
    t = np.arange(5.0)
    v = np.array([1.0, np.nan, 3.0, 5.0, 7.0])
    np.testing.assert_array_equal(centred_mean(t, v, 2.0), [1.0, 2.0, 4.0, 5.0, 6.0])
    # a window narrower than the sampling holds only the sample itself (NaN stays NaN)
    np.testing.assert_array_equal(centred_mean(t, v, 0.5), v)
    assert np.isnan(centred_mean(t, np.full(5, np.nan), 2.0)).all()


def test_segment_length_reads_both_halves_of_the_segment():
    assert segment_length({"robot": {"t_to_c": 0.25, "c_to_t": 0.5}}) == 0.75
    assert math.isnan(segment_length({"robot": {"t_to_c": 0.25}}))
    assert math.isnan(segment_length({"robot": {"c_to_t": 0.5}}))
    assert math.isnan(segment_length({}))


def test_window_speed_from_the_first_to_the_last_sample_inside_both_bounds():
    t = np.arange(5.0)
    x = t**2
    assert window_speed(t, x, 1.0, 3.0) == 4.0  # (9 − 1) / 2, both bounds inclusive
    assert window_speed(t, x, 0.5, 3.5) == 4.0
    assert window_speed(t, x, 0.0, 4.0) == 4.0  # (16 − 0) / 4
    x_nan = x.copy()
    x_nan[3] = np.nan
    assert window_speed(t, x_nan, 1.0, 3.0) == 3.0  # (4 − 1) / 1: NaN samples left out
    assert math.isnan(window_speed(t, x, 1.0, 1.0))  # one sample
    assert math.isnan(window_speed(np.array([1.0, 1.0]), np.array([0.0, 1.0]), 0.0, 2.0))


def test_speed_series_is_the_centred_difference_clipped_to_the_recording():
    t = np.arange(5.0)
    x = t**2
    # t = 0: [0, 1] → 1; t = 1: [0, 2] → 2; t = 2: [1, 3] → 4; t = 4: [3, 4] → 7
    np.testing.assert_array_equal(speed_series(t, x, 2.0), [1.0, 2.0, 4.0, 6.0, 7.0])
    assert np.isnan(speed_series(t, x, 0.0)).all()  # an empty window: no speed
    assert np.isnan(speed_series(np.array([1.0]), np.array([2.0]), 1.0)).all()
    assert speed_series(np.zeros(0), np.zeros(0), 1.0).size == 0


LAYOUT = [
    {"name": "a", "top": 0.0},
    {"name": "b", "top": -1.0, "present": False},
]


def test_a_restored_piece_takes_the_top_of_its_restore_event():
    events = pd.DataFrame(
        {"t": [2.0, 1.0], "event": ["restore", "remove"], "piece": ["a", "a"], "top": [0.5, 9.0]}
    )
    assert pieces_present(LAYOUT, events, 0.5) == [{"name": "a", "top": 0.0}]
    assert pieces_present(LAYOUT, events, 1.0) == []  # sorted by time: removed at 1 s
    assert pieces_present(LAYOUT, events, 2.0) == [{"name": "a", "top": 0.5}]
    no_top = events.drop(columns="top")
    assert pieces_present(LAYOUT, no_top, 2.0) == [{"name": "a", "top": 0.0}]


def test_absences_pair_each_remove_with_the_next_restore_only():
    events = pd.DataFrame(
        {
            "t": [4.0, 1.0, 2.0, 3.0, 5.0],
            "event": ["restore", "remove", "remove", "restore", "restore"],
            "piece": ["a", "a", "a", "a", "b"],
        }
    )
    # a second remove while absent keeps the first time; a restore while present is
    # nothing; b starts absent and comes back at 5 s
    assert absences(LAYOUT, events, 9.0) == [("a", 1.0, 3.0), ("b", -math.inf, 5.0)]
    assert absences(LAYOUT, events.iloc[1:2], 9.0) == [("a", 1.0, 9.0), ("b", -math.inf, 9.0)]


def _legs_table() -> pd.DataFrame:
    """Two samples of two legs, with leg 2's row at t = 1 missing and a row of a leg
    (3) the robot does not have."""
    return pd.DataFrame(
        {
            "t": [1.0, 0.0, 0.0, 1.0],
            "leg": [1, 2, 1, 3],
            "phase": [2, 1, 0, 1],
            "wait": [True, False, True, True],
            "contact": [True, True, False, True],
            "foot_x": [0.25, 0.5, 0.75, 9.0],
            "foot_z": [1.25, 1.5, 1.75, 9.0],
            "normal_force": [3.0, 4.0, 5.0, 9.0],
            "lost": [True, False, False, True],
        }
    )


def test_leg_samples_put_each_row_at_its_sample_and_leg():
    s = leg_samples(_legs_table(), 2)
    np.testing.assert_array_equal(s.t, [0.0, 1.0])
    assert s.n_legs == 2
    assert s.phase.dtype == np.int8
    np.testing.assert_array_equal(s.phase, [[0, 1], [2, NO_PHASE]])
    np.testing.assert_array_equal(s.wait, [[True, False], [True, False]])
    np.testing.assert_array_equal(s.contact, [[False, True], [True, False]])
    np.testing.assert_array_equal(s.foot_x, [[0.75, 0.5], [0.25, np.nan]])
    np.testing.assert_array_equal(s.foot_z, [[1.75, 1.5], [1.25, np.nan]])
    np.testing.assert_array_equal(s.normal_force, [[5.0, 4.0], [3.0, 0.0]])
    np.testing.assert_array_equal(s.lost, [[False, False], [True, False]])
    old = leg_samples(_legs_table().drop(columns="lost"), 2)  # recorded before the column
    assert old.lost.dtype == bool and not old.lost.any() and old.lost.shape == (2, 2)


def test_leg_samples_drop_rows_of_leg_zero():
    table = _legs_table()
    table.loc[1, "leg"] = 0
    s = leg_samples(table, 2)
    np.testing.assert_array_equal(s.phase, [[0, NO_PHASE], [2, NO_PHASE]])


def test_body_samples_in_body_order_and_the_centroid_of_the_c_points():
    """N = 2: columns T_1, C_1, T_2, C_2, T_3; a row of a point the robot lacks (T_4,
    C_0, C_3) is dropped; the missing C_2 at t = 1 reads NaN."""
    body = pd.DataFrame(
        {
            "t": [0.0] * 5 + [1.0] * 4,
            "point": ["T", "C", "T", "C", "T", "C", "T", "C", "C"],
            "index": [1, 1, 2, 2, 3, 1, 4, 0, 3],
            "x": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
            "z": [0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5, 8.5],
        }
    )
    b = body_samples(body, 2)
    np.testing.assert_array_equal(b.t, [0.0, 1.0])
    nan = np.nan
    np.testing.assert_array_equal(b.x, [[1, 2, 3, 4, 5], [nan, 6, nan, nan, nan]])
    np.testing.assert_array_equal(b.z, [[0.5, 1.5, 2.5, 3.5, 4.5], [nan, 5.5, nan, nan, nan]])
    np.testing.assert_array_equal(b.centroid_x()[:1], [3.0])  # (2 + 4) / 2


def test_wilson_interval_equals_its_closed_form():
    """1/4 at z = 1.96: centre (p + z²/2n)/(1 + z²/n) = 0.37247, half-width
    z/(1 + z²/n)·√(p(1−p)/n + z²/4n²) = 0.32689 (hand computation, 1e-5)."""
    low, high = wilson(1, 4)
    assert low == pytest.approx(0.37247 - 0.32689, abs=1e-5)
    assert high == pytest.approx(0.37247 + 0.32689, abs=1e-5)
    z = 1.0  # the z argument is used: 2/2 at z = 1 gives the low bound 2/3 exactly
    assert wilson(2, 2, z=z)[0] == pytest.approx(2 / 3, rel=1e-12)
    assert wilson(3, 3)[0] == pytest.approx(0.4385030, abs=1e-7)
    assert all(math.isnan(v) for v in wilson(0, 0))


def test_mean_interval_is_the_student_t_interval_of_the_finite_values():
    """1, 2, 3: mean 2, s = 1, t(0.975, 2) = 4.302653, half-width 4.302653/√3."""
    mean, low, high = mean_interval(np.array([1.0, 2.0, 3.0, np.nan]))
    half = 4.302652729749462 / math.sqrt(3)
    assert mean == 2.0
    assert low == pytest.approx(2.0 - half, rel=1e-12)
    assert high == pytest.approx(2.0 + half, rel=1e-12)
    mean, low, high = mean_interval(np.array([5.0, np.inf]))
    assert mean == 5.0 and math.isnan(low) and math.isnan(high)
    assert all(math.isnan(v) for v in mean_interval(np.array([])))


def test_bootstrap_interval_of_two_values_lies_between_them():
    """Resamples of {0, 1} have means 0, ½ or 1: the 2.5 % and 97.5 % points are 0 and
    1 (each mean drawn with probability ¼, ½, ¼)."""
    assert bootstrap_interval(np.array([0.0, 1.0]), 0) == (0.5, 0.0, 1.0)


def test_mean_interval_of_two_values():
    """1, 3: mean 2, s = √2, half-width t(0.975, 1)·√2/√2 = 12.706."""
    assert mean_interval(np.array([1.0, 3.0])) == pytest.approx((2.0, -10.7062047, 14.7062047))


def test_bootstrap_interval_is_the_percentile_one_drawn_from_the_seed():
    """A skewed sample, where the percentile and BCa intervals differ: the interval is
    scipy's percentile bootstrap with 9999 resamples from ``default_rng(seed)``."""
    v = np.array([0.0, 0.0, 0.0, 1.0, 5.0, 0.5])
    expected = stats.bootstrap(
        (v,), np.mean, n_resamples=9999, method="percentile", rng=np.random.default_rng(3)
    ).confidence_interval
    bca = stats.bootstrap((v,), np.mean, method="BCa", rng=np.random.default_rng(3))
    assert bca.confidence_interval.low != expected.low  # the sample tells them apart
    assert bootstrap_interval(v, 3) == (v.mean(), expected.low, expected.high)


def test_fisher_exact_of_groups_of_one():
    """1/1 against 0/1: the table [[1, 0], [0, 1]] and its mirror are the only ones with
    these margins, each of probability ½: p = 1."""
    assert fisher_exact(1, 1, 0, 1) == 1.0
    assert math.isnan(fisher_exact(1, 1, 0, 0))


def test_empty_stand_in_tables_have_the_documented_dtypes(tmp_path):
    """A run directory with nothing in it: every table an empty frame whose float
    columns are float (so that arithmetic on them works) and the others object."""
    tables = load_run(tmp_path)
    assert tables.missing == ("manifest.json", "legs.parquet", "body.parquet", "events.parquet")
    for name in TABLE_COLUMNS:
        frame = getattr(tables, name)
        assert list(frame.columns) == list(TABLE_COLUMNS[name]) and frame.empty
        for column in frame.columns:
            expected = (
                float
                if column
                in ("t", "foot_x", "foot_z", "x_l", "normal_force", "x", "z", "x_start", "x_end")
                else object
            )
            assert frame[column].dtype == expected, (name, column)


def test_undefined_metrics_series_are_float_columns():
    _, series = compute_metrics(empty())
    assert series.empty and all(dtype == np.float64 for dtype in series.dtypes)


def test_wave_number_from_lags_needs_every_neighbour_pair():
    """Three legs, two pairs: with either pair's cycles missing (no NaN anywhere) the
    wave number is undefined; with both it is the sum of the mean lags."""
    cycles = pd.DataFrame({"leg": [1, 1, 2, 3], "lag": [0.25, 0.75, 0.125, np.nan]})
    assert wave_number_from_lags(cycles, 3) == 0.5 + 0.125
    assert math.isnan(wave_number_from_lags(cycles[cycles["leg"] != 2], 3))
    assert math.isnan(wave_number_from_lags(cycles[cycles["leg"] != 1], 3))


def test_events_at_one_time_apply_in_their_recorded_order():
    """18 events of piece "a" at t = 1 s, alternating remove/restore (the last one a
    restore), listed before three removes at 0.5 s: the time sort must keep the
    recorded order of simultaneous events (a quicksort of this table puts a remove
    last)."""
    events = pd.DataFrame(
        {
            "t": np.r_[np.ones(18), np.full(3, 0.5)],
            "event": ["remove", "restore"] * 9 + ["remove"] * 3,
            "piece": ["a"] * 21,
        }
    )
    assert [p["name"] for p in pieces_present(LAYOUT[:1], events, 1.0)] == ["a"]
    # each restore at 1 s ends an absence (the first one begun at 0.5 s), and the last
    # event is a restore: no absence runs to the end
    assert absences(LAYOUT[:1], events, 2.0) == [("a", 0.5, 1.0)] + [("a", 1.0, 1.0)] * 8


def test_leg_statistics_per_leg_of_hand_made_cycles():
    """Leg 1: two cycles (periods 0.5 and 0.75 s, duty 0.4 and 0.6, lags 0.25 and
    NaN); leg 2: one cycle without a stance time; leg 3: none. Contact over the samples
    at t ≥ 1 s only."""
    cycles = pd.DataFrame(
        {
            "leg": [1, 1, 2],
            "t": [0.0, 0.5, 0.0],
            "period": [0.5, 0.75, 0.25],
            "lag": [0.25, np.nan, 0.125],
            "stance": [0.2, 0.45, np.nan],  # leg 2 without a lift-off: its lag counts
            "duty_factor": [0.4, 0.6, np.nan],
        }
    )
    contact = np.array([[True, True, True], [True, False, False], [False, False, True]])
    samples = leg_samples(
        pd.DataFrame(
            {
                "t": np.repeat([0.0, 1.0, 2.0], 3),
                "leg": np.tile([1, 2, 3], 3),
                "phase": 0,
                "wait": False,
                "contact": contact.ravel(),
                "foot_x": 0.0,
                "foot_z": 0.0,
                "normal_force": 0.0,
            }
        ),
        3,
    )
    stats = leg_statistics(cycles, samples, 1.0)
    assert list(stats.columns) == [
        "leg",
        "cycles",
        "period",
        "duty_factor",
        "lag",
        "contact_fraction",
    ]
    assert stats["leg"].tolist() == [1, 2, 3]
    assert stats["cycles"].tolist() == [2, 1, 0]
    np.testing.assert_array_equal(stats["period"], [0.625, 0.25, np.nan])
    np.testing.assert_allclose(stats["duty_factor"], [0.5, np.nan, np.nan])
    np.testing.assert_allclose(stats["lag"], [0.25, 0.125, np.nan])
    np.testing.assert_array_equal(stats["contact_fraction"], [0.5, 0.0, 0.5])
    late = leg_statistics(cycles, samples, 2.0)  # only the last sample
    np.testing.assert_array_equal(late["contact_fraction"], [0.0, 0.0, 1.0])
    none = leg_statistics(cycles, samples, 3.0)  # no sample at or after t_from
    assert none["contact_fraction"].isna().all() and len(none) == 3
    assert none["contact_fraction"].dtype == np.float64


def test_read_metrics_series(tmp_path):
    assert read_metrics_series(tmp_path) is None
    frame = pd.DataFrame({"t": [0.0, 0.01], "speed": [0.5, 0.25]})
    frame.to_parquet(tmp_path / "metrics.parquet", index=False)
    pd.testing.assert_frame_equal(read_metrics_series(tmp_path), frame)
    pd.testing.assert_frame_equal(read_metrics_series(str(tmp_path)), frame)


def test_speeds_of_two_samples_and_of_repeated_times():
    # two samples are enough for a speed
    np.testing.assert_array_equal(
        speed_series(np.array([0.0, 2.0]), np.array([0.0, 1.0]), 4.0), [0.5, 0.5]
    )
    # a repeated first time: the window still spans 0 → 1 s
    assert window_speed(np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 2.0]), 0.0, 1.0) == 2.0


def test_statistics_of_a_report_column_with_undefined_values():
    """Report columns hold None where a metric is undefined (object dtype): they read
    as NaN and are left out."""
    column = pd.Series([0.5, None, 1.5], dtype=object)
    assert mean_interval(column)[0] == 1.0
    assert bootstrap_interval(column, 0)[0] == 1.0
