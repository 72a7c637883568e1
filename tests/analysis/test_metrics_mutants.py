"""`centipede.analysis.metrics` beyond the scalars of `compute_metrics`: the lost-leg
renumbering, the files `write_metrics` leaves, `has_metrics` (mutation campaign,
docs/testing.md). Exact values: the inputs are hand-made tables of a few rows."""

import copy
import json

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from analysis.synthetic_gait import (
    _replace,
    standing,
    truncated,
    wave_gait,
    with_leg_lost,
    write_run,
)
from centipede.analysis import compute_metrics, run_metrics, write_metrics
from centipede.analysis.definitions import METRICS, SERIES
from centipede.analysis.metrics import _renumbered, has_metrics


def test_renumbered_keeps_the_working_legs_ranked_head_to_tail():
    """Legs 1…4 with leg 2 lost: legs 1, 3, 4 become 1, 2, 3; the lost leg's events and
    rows naming no leg of the robot (0, 5) are dropped; the leg numbers stay integers
    (they are compared with and indexed by integer leg numbers downstream)."""
    events = pd.DataFrame(
        {"t": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6], "leg": [1, 2, 3, 4, 5, 0], "to": [0] * 6}
    )
    out = _renumbered(events, np.array([1, 3, 4]), 4)
    expected = pd.DataFrame(
        {"t": [0.1, 0.3, 0.4], "leg": np.array([1, 2, 3], dtype=np.int64), "to": [0] * 3},
        index=[0, 2, 3],
    )
    pd.testing.assert_frame_equal(out, expected)


def test_summary_rebuilt_from_the_manifest_keeps_its_status_and_reason(tmp_path):
    """A run without summary.json gets the manifest's status and reason, and the series
    file holds exactly the documented columns (no stored index column)."""
    tables = truncated(wave_gait(n_ticks=401), 3.0)
    manifest = {**tables.manifest, "reason": "joint speed over the limit at t = 3 s"}
    run_dir = write_run(tables, tmp_path / "run")
    (run_dir / "manifest.json").write_text(json.dumps(manifest))
    (run_dir / "summary.json").unlink()
    write_metrics(run_dir)
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["status"] == "diverged"
    assert summary["reason"] == "joint speed over the limit at t = 3 s"
    assert pq.read_schema(run_dir / "metrics.parquet").names == list(SERIES)


def test_has_metrics_needs_every_metric():
    full = {key: None for key in METRICS}
    assert has_metrics(full)
    assert not has_metrics({k: v for k, v in full.items() if k != list(METRICS)[-1]})
    assert not has_metrics({})


def _with_config(tables, change):
    manifest = copy.deepcopy(tables.manifest)
    change(manifest["config"])
    return _replace(tables, manifest=manifest)


@pytest.mark.parametrize(
    ("duration", "record_dt", "complete"),
    [
        (8.25, 0.5, True),  # last sample (8 s) exactly half a step short: complete
        (8.2, 0.5, True),  # 0.4 of a step short
        (8.01, 0.01, False),  # a whole sample missing
    ],
)
def test_a_recording_is_complete_within_half_a_record_step_of_the_duration(
    duration, record_dt, complete
):
    """Sample times are float multiples of record_dt, so the last one may fall short of
    the duration by rounding; half a step tells that from a missing sample. The 801
    samples end at 8 s; binary durations and steps put 8 s exactly on the boundary."""
    tables = _with_config(
        wave_gait(n_ticks=801),
        lambda c: c["sim"].update(duration=duration, record_dt=record_dt),
    )
    m, _ = compute_metrics(tables)
    assert m["recording_complete"] is complete
    assert any("the recording stops" in w for w in m["metric_warnings"]) is not complete


def test_window_is_the_last_half_of_a_recording_that_starts_late():
    """Samples from 1 s to 8 s: the window starts at 8 − ½·7 = 4.5 s (not 8 − ½·8)."""
    tables = wave_gait(n_ticks=801)
    tables = _replace(
        tables,
        legs=tables.legs[tables.legs["t"] >= 1.0],
        body=tables.body[tables.body["t"] >= 1.0],
        events=tables.events[tables.events["t"] >= 1.0],
    )
    m, _ = compute_metrics(tables)
    assert m["window_start"] == 4.5 and m["window_end"] == 8.0


def test_a_config_without_controller_section_leaves_order_undefined_not_an_error():
    """x_pep and x_aep come from the controller section: without it the null of the
    order has no stroke geometry, so order and convergence are undefined (said)."""
    m, _ = compute_metrics(_with_config(wave_gait(n_ticks=801), lambda c: c.pop("controller")))
    assert (
        "order and convergence undefined: the config lacks x_pep, x_aep or the segment"
        in m["metric_warnings"]
    )
    assert m["order_threshold"] is None and m["converged"] is None
    assert m["wave_number_lags"] == pytest.approx(2.0, abs=1e-12)


def test_a_robot_standing_still_has_no_step_and_undefined_step_metrics():
    """Every leg in stance throughout: no touchdown, so no cycle; the means over no
    cycles and no follow errors are undefined (None), not an error."""
    m, _ = compute_metrics(standing(n_ticks=201))
    assert m["n_step_cycles"] == 0 and m["legs_without_steps"] == list(range(1, 21))
    assert m["duty_factor"] is None and m["step_period"] is None
    assert m["follow_error_mean"] is None and m["follow_error_abs_mean"] is None


def _shifted_behind(tables, leg: int, dx: float):
    """The same run with the feet of ``leg`` and every leg behind it ``dx`` (m) further
    forward, all run long (the legs table and the events): those legs land on their own
    footholds, ``dx`` ahead of the ones in front of ``leg`` use."""
    legs, events = tables.legs.copy(), tables.events.copy()
    for table in (legs, events):
        behind = table["leg"] >= leg
        table.loc[behind, "foot_x"] += dx
        table.loc[behind, "x_l"] += dx
    return _replace(tables, legs=legs, events=events)


def _window_touchdowns(leg: int) -> int:
    """Touchdowns of ``leg`` (1-based) of the default `wave_gait` at t ≥ 9.5 s: ticks
    4·(leg − 1) + 38·m on the sample times k·0.01 s, k = 0 … 1900."""
    t = np.arange(1901) * 0.01
    ticks = np.arange(4 * (leg - 1), 1901, 38)
    return int((t[ticks] >= 9.5).sum())


@pytest.mark.parametrize("mode", ["nearest", "none"])
def test_follow_errors_behind_a_lost_leg_take_the_configured_front_neighbour(mode):
    """Leg 10 lost and legs 11–20 landing 2 mm ahead of legs 1–9's footholds: behind the
    gap, leg 11's leg in front is leg 9 ("nearest": 2 mm error, more than the 0.9 mm
    tolerance) or none ("none": not counted); legs 12–20 follow their neighbour exactly
    either way. So "nearest" gives a mean error of 2 mm · n₁₁ / n and a fraction
    (n − n₁₁) / n on the front foothold (n touchdowns with a leg in front in the
    window), "none" 0 and 1. Leg 9 is in stance when leg 11 lands (8 ticks after it, of a
    19-tick stance), so every error is defined; float rounding of the foot positions:
    1e-12."""
    dx = 2e-3
    tables = _shifted_behind(with_leg_lost(wave_gait(), 10), 11, dx)
    tables = _with_config(tables, lambda c: c["controller"].update(lost_front_neighbour=mode))
    m, _ = compute_metrics(tables)
    n_11 = _window_touchdowns(11)
    followers = [2, 3, 4, 5, 6, 7, 8, 9, 12, 13, 14, 15, 16, 17, 18, 19, 20]
    n = sum(_window_touchdowns(leg) for leg in followers)
    if mode == "nearest":
        n += n_11
        expected_error, on_front = dx * n_11 / n, (n - n_11) / n
    else:
        expected_error, on_front = 0.0, 1.0
    assert m["lost_legs"] == [10]
    assert m["follow_error_mean"] == pytest.approx(expected_error, abs=1e-12)
    assert m["follow_error_abs_mean"] == pytest.approx(expected_error, abs=1e-12)
    assert m["touchdowns_on_front_foothold"] == on_front


ONE_LEG = "one working leg: there is no wave along the body"


@pytest.mark.parametrize(("n_legs", "lost", "lag_ticks"), [(2, None, 4), (3, 2, 8)])
def test_two_working_legs_have_one_pair_and_a_wave(n_legs, lost, lag_ticks):
    """Two working legs (a two-leg robot, or three legs with the middle one lost) make
    one neighbour pair: its lag (4 or 8 ticks of 38) is the wave number and the mean
    lag, and there is no one-working-leg warning. Float rounding: 1e-12."""
    tables = wave_gait(n_legs=n_legs)
    m, _ = compute_metrics(with_leg_lost(tables, lost) if lost else tables)
    assert ONE_LEG not in m["metric_warnings"]
    assert m["legs_without_steps"] == []
    assert m["wave_number_lags"] == pytest.approx(lag_ticks / 38, abs=1e-12)
    assert m["phase_lag_mean"] == pytest.approx(lag_ticks / 38, abs=1e-12)
    assert m["wave_number_groups"] is not None and m["wave_number_spectral"] is not None


def test_one_working_leg_has_no_wave_and_says_so():
    """A two-leg robot whose tail leg is lost: no neighbour pair, so every wave number,
    the mean lag and convergence are undefined (None), with the warning that says why;
    the head still steps (25 cycles start in the window: its touchdowns at 38·m ticks
    from 9.50 s to 18.62 s, the last cycle ending on the last sample)."""
    m, _ = compute_metrics(with_leg_lost(wave_gait(n_legs=2), 2))
    assert ONE_LEG in m["metric_warnings"]
    assert m["n_step_cycles"] == 25 and m["legs_without_steps"] == []
    for key in (
        "wave_number_lags",
        "wave_number_groups",
        "wave_number_spectral",
        "phase_lag_mean",
        "converged",
    ):
        assert m[key] is None, key


def test_run_metrics_of_a_run_directory_are_those_of_its_tables(tmp_path):
    """`run_metrics` reads the run directory (a path given as text too) and analyses
    what it read: Parquet keeps every float64 bit, so the scalars and the series are
    exactly those of the tables in memory."""
    tables = wave_gait(n_ticks=401)
    run_dir = write_run(tables, tmp_path / "run")
    scalars, series = run_metrics(str(run_dir))
    expected_scalars, expected_series = compute_metrics(tables)
    assert scalars == expected_scalars
    pd.testing.assert_frame_equal(series, expected_series)
