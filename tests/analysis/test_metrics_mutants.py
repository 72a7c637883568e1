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
    FOOT_RADIUS,
    SEGMENT,
    X_AEP,
    X_PEP,
    _replace,
    disordered,
    standing,
    truncated,
    wave_gait,
    with_leg_lost,
    write_run,
)
from centipede.analysis import compute_metrics, run_metrics, write_metrics
from centipede.analysis.definitions import METRICS, SERIES
from centipede.analysis.footholds import foothold_tolerance, footholds_under_body
from centipede.analysis.metrics import _renumbered, has_metrics
from centipede.analysis.order import StrokeGeometry, initial_state_lags, null_quantile
from centipede.analysis.samples import leg_samples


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
    # both feet off the ground for 15 ticks of every 38: not physically valid, said
    assert "physically invalid run: airborne" in m["metric_warnings"]
    assert m["legs_without_steps"] == []
    # one pair has R = 1 whatever its lag (and so has every draw of the null): the order
    # and convergence are undefined, and the warning says why, not "not converged"
    assert m["order_threshold"] is None and m["converged"] is None
    assert m["order_cycles"] == 0
    assert (
        "order and convergence undefined: 2 working leg(s): one neighbour pair at most, "
        "whose order R is 1 whatever its lag" in m["metric_warnings"]
    )
    assert not [w for w in m["metric_warnings"] if w.startswith(("not converged", "convergence"))]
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
    assert not [w for w in m["metric_warnings"] if "lacks x_pep" in w]  # the config is fine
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


def test_the_null_of_the_order_draws_from_the_run_s_seed():
    """The order threshold is a quantile of random initial states drawn from the run's
    seed (manifest.json's ``seed``): the same seed gives the same threshold to the bit,
    another seed another one, and a manifest without a seed draws as seed 0."""
    tables = wave_gait(n_ticks=401)

    def threshold(**seed):
        manifest = {k: v for k, v in tables.manifest.items() if k != "seed"} | seed
        return compute_metrics(_replace(tables, manifest=manifest))[0]["order_threshold"]

    without = threshold()
    assert without == threshold(seed=0)
    assert threshold(seed=1) == threshold(seed=1) != without


def _events_moved(tables, leg: int, ticks: int):
    """The same run with the events (phase signal) of ``leg`` ``ticks`` recording steps
    of 10 ms later; those moved past the last sample (19 s) dropped."""
    ev = tables.events.copy()
    mine = ev["leg"] == leg
    ev.loc[mine, "t"] = (np.round(ev.loc[mine, "t"] / 0.01) + ticks) * 0.01
    ev = ev[ev["t"] <= 19.0 + 1e-9]
    return _replace(tables, events=ev.sort_values(["t", "leg"], kind="stable"))


def test_the_lag_series_is_summed_on_the_branch_of_the_window_s_wave():
    """Leg 2 stepping 16 ticks late: the pair (1, 2) lags 20/38 and (2, 3) 26/38 (both
    past ½), the 17 others 4/38. On [−½, ½) the sum is 1.0 waves, retrograde, so the
    lags are summed on the retrograde branch [−¼, ¾): (20 + 26 + 17·4)/38 = 3 waves,
    the scalar and every sample of the windowed series alike (float rounding: 1e-12)."""
    m, series = compute_metrics(_events_moved(wave_gait(), 2, 16))
    assert m["wave_direction"] == "retrograde"
    assert m["wave_number_lags"] == pytest.approx(3.0, abs=1e-12)
    np.testing.assert_allclose(series["wave_number_lags"], 3.0, atol=1e-12)


def test_a_pair_without_a_lag_in_the_window_leaves_wave_number_a_undefined():
    """Leg 20 stops stepping after its touchdown at 10.26 s, and leg 19 pauses from 9 s
    to 10.98 s: both have complete cycles in the window (from 9.5 s), but no touchdown
    of leg 20 follows any of leg 19's there, so the pair (19, 20) has no lag. Wave
    number (a), the mean lag and the direction are undefined, said; the other wave
    numbers stay; before 9 s the windowed series (on [−½, ½), no direction to choose a
    branch) is the 19 lags of 4/38: 2 waves (float rounding: 1e-12)."""
    tables = wave_gait()
    ev = tables.events
    tick = np.round(ev["t"].to_numpy() / 0.01)
    leg = ev["leg"].to_numpy()
    gone = ((leg == 19) & (tick >= 900) & (tick < 1080)) | ((leg == 20) & (tick > 1030))
    m, series = compute_metrics(_replace(tables, events=ev[~gone]))
    assert m["legs_without_steps"] == []
    assert m["metric_warnings"] == [
        "a neighbour pair has no phase lag in the window: wave number (a) and the "
        "direction are undefined"
    ]
    assert m["wave_number_lags"] is None and m["phase_lag_mean"] is None
    assert m["wave_direction"] is None and m["wave_number_groups"] is not None
    early = series["t"].between(4.0, 6.0)
    np.testing.assert_allclose(series["wave_number_lags"][early], 2.0, atol=1e-12)


def test_a_tail_leg_landing_once_in_the_window_leaves_the_waves_undefined():
    """Leg 20 (the tail) stops at 9 s and lands once more, at 18.62 s: no complete cycle
    in the window, so the waves are undefined, said, although every pair has a lag (leg
    20 lands after each start of leg 19's window cycles): wave number (a) is undefined
    with the others, not a sum over those lags. With no direction there is no branch to
    choose: the windowed series sums on [−½, ½). Leg 2 steps 16 ticks late (as above),
    so that the branch matters: early in the run (4–6 s) the series is
    (−18 − 12 + 17·4)/38 = 1 wave, not the retrograde branch's 3 (float rounding:
    1e-12)."""
    tables = _events_moved(wave_gait(), 2, 16)
    ev = tables.events
    tick = np.round(ev["t"].to_numpy() / 0.01)
    gone = (ev["leg"].to_numpy() == 20) & (tick >= 900) & (tick != 1862)
    m, series = compute_metrics(_replace(tables, events=ev[~gone]))
    assert m["legs_without_steps"] == [20]
    assert (
        "legs [20] have no complete step cycle in the window: wave numbers, direction and "
        "convergence are undefined" in m["metric_warnings"]
    )
    for key in ("wave_number_lags", "phase_lag_mean", "wave_direction", "wave_number_groups"):
        assert m[key] is None, key
    # convergence is not judged either, although R is defined in all 49 body cycles
    assert m["order_cycles"] == 49
    for key in (
        "convergence_time",
        "order_persistence",
        "steady_order_time",
        "order_parameter_mean",
        "order_parameter_first",
    ):
        assert m[key] is None, key
    early = series["t"].between(4.0, 6.0)
    np.testing.assert_allclose(series["wave_number_lags"][early], 1.0, atol=1e-12)


def _null_threshold(n_legs: int, duty: float) -> float:
    """The order threshold of `compute_metrics` computed by hand: the 99 % quantile of
    R over the null's lags, drawn first from the seed-0 generator for the synthetic
    robot's stroke and segment and the given duty factor."""
    geometry = StrokeGeometry(x_pep=X_PEP, x_aep=X_AEP, spacing=SEGMENT, duty=duty)
    rng = np.random.default_rng(0)
    return null_quantile(initial_state_lags(rng, n_legs, geometry), n_legs - 1, rng)


@pytest.mark.parametrize(
    ("tables", "duty"),
    [(wave_gait(stance=25, n_ticks=401), 25 / 38), (standing(n_ticks=201), 0.5)],
    ids=["stance-25-of-38", "standing"],
)
def test_the_null_of_the_order_takes_the_gait_s_duty_factor(tables, duty):
    """The null's random initial states are read as phases with the run's duty factor
    (25/38 for a stance of 25 ticks of 38), or ½ when there is no step cycle to measure
    it (a robot standing still): the threshold is that quantile, to the bit."""
    m, _ = compute_metrics(tables)
    assert m["order_threshold"] == _null_threshold(20, duty)


def test_a_robot_pressing_down_without_moving_fails_two_criteria_and_says_both():
    """Standing still with 0.1 N on every foot: 0.1 N over a weight of 21.9 mN is 4.6
    body weights (more than 2), and the body never moves (a stall from the first
    sample): the warning names both failed criteria, in the order of the checks."""
    tables = standing(n_ticks=201)
    legs = tables.legs.assign(normal_force=0.1)
    m, _ = compute_metrics(_replace(tables, legs=legs))
    assert m["validity_failures"] == ["peak_leg_load", "stall"]
    assert "physically invalid run: peak_leg_load, stall" in m["metric_warnings"]
    assert m["stall_time"] == pytest.approx(2.01, abs=1e-12)  # all 201 samples × 10 ms


def test_a_config_without_a_mass_leaves_validity_undefined_and_says_why():
    """No ``mass_c``: no body weight, so the peak leg load (a multiple of it) and with
    it physical validity cannot be judged."""
    tables = _with_config(wave_gait(n_ticks=401), lambda c: c["robot"].pop("mass_c"))
    m, _ = compute_metrics(tables)
    assert m["metric_warnings"] == [
        "physical validity undefined: the config lacks masses or speeds"
    ]
    assert m["physically_valid"] is None and m["peak_leg_load"] is None


def test_a_run_without_body_table_has_no_speed_and_no_stall():
    """body.parquet missing (said): no centroid, so no speed (None, an all-NaN series)
    and no stall can be seen; the criteria of the legs are still judged."""
    tables = wave_gait(n_ticks=401)
    tables = _replace(tables, body=tables.body.iloc[:0], missing=("body.parquet",))
    m, series = compute_metrics(tables)
    assert m["metric_warnings"] == ["body.parquet is missing"]
    assert m["speed"] is None and m["stride_length"] is None
    assert series["speed"].isna().all() and len(series) == 401
    assert series["speed"].dtype == np.float64  # NaN, not None: a float column on file
    assert m["stall_time"] == 0.0 and m["physically_valid"] is True
    assert m["body_touched_ground"] is False  # no body point, no body force


def test_a_gait_ordered_only_after_the_window_start_has_not_converged():
    """Legs at random phases until 10.64 s (`disordered`, seed 0), the wave after:
    ordered from 10.64 s, after the window start (9.5 s), so not converged, said, even
    though every judged cycle of the window is then ordered (a fraction of 1 would pass
    the second test alone); the order persists without a lapse from then on. Float
    rounding of the cycle starts: 1e-9."""
    m, series = compute_metrics(disordered(wave_gait(), 0.0, 10.64, 0.38))
    # R of the first body cycle (0–0.38 s, 38 samples), not of the second
    r = series["order_parameter"]
    assert m["order_parameter_first"] == r[0] and r[0] != r[38]
    assert m["convergence_time"] == pytest.approx(10.64, abs=1e-9)
    assert m["ordered_fraction"] == 1.0 and m["converged"] is False
    # persistence counts from the convergence on, not the disordered cycles before it
    assert m["order_persistence"] == 1.0 and m["order_lapses"] == 0
    assert m["metric_warnings"] == [
        "not converged: no 3 consecutive body cycles with the neighbour-lag order R above "
        "the null's 99% quantile starting by the window start 9.50 s"
    ]


def test_a_gait_ordered_early_but_disordered_in_the_window_has_not_converged():
    """Ordered from the start, then legs at random phases from 10.26 s to 17.1 s (seed
    0): ordered by 0 s, but fewer than half of the window's judged body cycles are
    ordered, so not converged, said with that fraction."""
    m, _ = compute_metrics(disordered(wave_gait(), 10.26, 17.1, 0.38))
    fraction = m["ordered_fraction"]
    assert m["convergence_time"] == 0.0 and fraction < 0.5 and m["converged"] is False
    assert m["metric_warnings"] == [
        f"not converged: ordered by 0.00 s, but only {fraction:.0%} of the analysis "
        "window's body cycles are ordered (at least 50% needed)"
    ]


def test_a_gait_ordered_from_exactly_the_window_start_has_converged():
    """Random phases until the window start, the wave from there: ordered "by" the
    window start includes it. Recording step 0.125 s and period 38 steps (4.75 s): the
    times, the window start 118.75 s and the body cycle starts (25 periods) are exact
    binary fractions, so the boundary is met exactly."""
    m, _ = compute_metrics(disordered(wave_gait(dt=0.125), 0.0, 118.75, 4.75))
    assert m["window_start"] == 118.75 and m["convergence_time"] == 118.75
    assert m["convergence_cycles"] == 25.0  # 118.75 s / 4.75 s, exact
    assert m["converged"] is True


def _phase_rolled(tables, leg: int, ticks: int):
    """The same run with the recorded phase of ``leg`` ``ticks`` samples later
    (circularly; the events and the contacts unchanged)."""
    legs = tables.legs.copy()
    mine = (legs["leg"] == leg).to_numpy()
    legs.loc[mine, "phase"] = np.roll(legs.loc[mine, "phase"].to_numpy(), ticks)
    return _replace(tables, legs=legs)


@pytest.mark.parametrize(
    ("change", "largest"),
    [
        (lambda t: _events_moved(t, 2, 16), "wave_number_lags"),
        (lambda t: _phase_rolled(t, 2, 16), "wave_number_groups"),
    ],
    ids=["events-of-leg-2-late", "phase-of-leg-2-late"],
)
def test_the_spread_of_the_wave_numbers_is_over_all_three_estimates(change, largest):
    """Leg 2 late in its events only (wave number (a) 3, (b) 2) or in its recorded
    phase only ((a) 2, (b) 2.58): each time a different estimate is the largest, and
    the spread is the largest minus the smallest of all three (float rounding:
    1e-12); more than 1 wave is inconsistent, said with both numbers."""
    m, _ = compute_metrics(change(wave_gait()))
    estimates = [m[k] for k in ("wave_number_lags", "wave_number_groups", "wave_number_spectral")]
    assert max(estimates) == m[largest]
    spread = max(estimates) - min(estimates)
    assert m["wave_number_spread"] == pytest.approx(spread, abs=1e-12)
    assert m["gait_metrics_consistent"] is (spread <= 1.0)
    disagree = (
        f"the gait metrics disagree: wave numbers (a)–(c) spread {spread:.2f} waves, "
        f"support / (duty·N) off 1 by {m['support_duty_deviation']:.2f}"
    )
    assert (disagree in m["metric_warnings"]) is (spread > 1.0)


def test_a_block_in_the_layout_is_crossed_and_judged_over_its_stretch():
    """A block over [0.8, 0.81] m in the manifest's layout: the head T_1 (at
    0.1 m/s · t + 2 mm) reaches it at 7.98 s, the tail T_21 (0.1 m/s · t − 78 mm) leaves
    it at 8.88 s; the run crosses it, and the criteria over that stretch are those of
    the uniform gait (peak load 4 mN over the weight, valid). A manifest without a
    layout is flat ground: nothing to cross, no stretch to judge. A body point loaded
    by the ground makes the crossing no success."""
    tables = wave_gait()
    layout = [
        {"name": "ground_1", "x_start": -0.2, "x_end": 0.8, "top": 0.0},
        {"name": "block_1", "x_start": 0.8, "x_end": 0.81, "top": 1e-3},
        {"name": "ground_2", "x_start": 0.81, "x_end": 2.0, "top": 0.0},
    ]
    m, _ = compute_metrics(_replace(tables, manifest={**tables.manifest, "terrain_layout": layout}))
    assert (m["obstacle_start"], m["obstacle_end"]) == (0.8, 0.81)
    assert m["crossed"] is True and m["crossing_physically_valid"] is True
    (block,) = m["obstacle_validity"]
    assert block["piece"] == "block_1"
    assert (block["t_on"], block["t_off"]) == pytest.approx((7.98, 8.88), abs=1e-9)
    assert block["peak_leg_load"] == m["peak_leg_load"] and block["physically_valid"] is True
    # a body point loaded once (1 mN, at 8 s): the body touched the ground, no success
    body = tables.body.copy()
    body.loc[np.isclose(body["t"], 8.0) & (body["point"] == "C"), "normal_force"] = 1e-3
    touched = _replace(tables, body=body, manifest={**tables.manifest, "terrain_layout": layout})
    m, _ = compute_metrics(touched)
    assert m["body_touched_ground"] is True and m["crossing_success"] is False
    flat = {k: v for k, v in tables.manifest.items() if k != "terrain_layout"}
    m, _ = compute_metrics(_replace(tables, manifest=flat))
    assert m["crossed"] is None and m["obstacle_validity"] == []


def test_exactly_half_of_the_window_ordered_is_converged():
    """Ordered from the start, then random phases from 9.88 s to 14.44 s (seed 1, a
    draw found to leave exactly 11 of the window's 22 judged body cycles ordered): half
    is the least that counts as converged (at least 50 %), so converged, no warning."""
    m, _ = compute_metrics(disordered(wave_gait(), 9.88, 14.44, 0.38, seed=1))
    assert m["ordered_fraction"] == 0.5 and m["convergence_time"] == 0.0
    assert m["converged"] is True and m["metric_warnings"] == []


def test_the_window_s_order_includes_the_body_cycle_starting_at_its_start():
    """Random phases from 113 s to 128.25 s on the exact binary grid (0.125 s steps,
    period 4.75 s): the body cycle that starts exactly at the window start (118.75 s,
    25 periods) is the last disordered one (R ≈ 0.54) and belongs to the window, so the
    window's mean R is that of the judged cycles starting at or after 118.75 s, read
    from the series at each cycle start (float rounding: 1e-12)."""
    m, series = compute_metrics(disordered(wave_gait(dt=0.125), 113.0, 128.25, 4.75))
    k = np.arange(len(series))
    starts = series["order_parameter"][(k % 38 == 0) & (series["t"] >= 118.75)].dropna()
    assert series["t"][starts.index[0]] == 118.75 and starts.iloc[0] < 0.6
    assert m["order_parameter_mean"] == pytest.approx(starts.mean(), abs=1e-12)


def test_a_touchdown_exactly_the_tolerance_from_the_front_foothold_is_on_it():
    """Leg 10's touchdown at 11.76 s (tick 36 + 38·30) moved to exactly the foothold
    tolerance (0.9 mm) ahead of leg 9's foot, which is set to x = 0 at that sample: the
    follow error is then the tolerance to the bit (a difference from 0), and "on the
    front foothold" includes the tolerance, so every touchdown still counts."""
    tables = wave_gait()
    tolerance = foothold_tolerance(FOOT_RADIUS)
    legs = tables.legs.copy()
    at = np.isclose(legs["t"], 11.76, atol=1e-9)
    legs.loc[at & (legs["leg"] == 9), "foot_x"] = 0.0
    legs.loc[at & (legs["leg"] == 10), "foot_x"] = tolerance
    m, _ = compute_metrics(_replace(tables, legs=legs))
    assert m["touchdowns_on_front_foothold"] == 1.0
    assert m["follow_error_abs_mean"] > 0.0


def test_the_foothold_spacing_cv_is_its_standard_deviation_over_its_mean():
    """Legs 11–20 landing 2 mm ahead of legs 1–10: the footholds under the body are no
    longer evenly spaced, and the coefficient of variation is the standard deviation
    of the per-sample spacings in the window over their mean (float rounding: 1e-12)."""
    tables = _shifted_behind(wave_gait(), 11, 2e-3)
    m, _ = compute_metrics(tables)
    legs = leg_samples(tables.legs, 20)
    under = footholds_under_body(legs.foot_x, legs.contact, foothold_tolerance(FOOT_RADIUS))
    spacing = under.spacing[legs.t[under.row] >= 9.5]
    assert spacing.std() > 0.0
    assert m["foothold_spacing_cv"] == pytest.approx(spacing.std() / spacing.mean(), abs=1e-12)


def test_a_leg_lost_at_the_last_sample_is_lost_and_out_of_the_gait():
    """Leg 10 lost at the last sample only (19 s): ``lost_legs`` lists the legs lost at
    the end of the run, and the gait is that of the legs working through the whole
    window: 19 legs, the pair (9, 11) lagging 8/38, 2 waves (float rounding: 1e-12)."""
    tables = wave_gait()
    legs = tables.legs.assign(lost=(tables.legs["leg"] == 10) & (tables.legs["t"] > 18.995))
    m, _ = compute_metrics(_replace(tables, legs=legs))
    assert m["lost_legs"] == [10]
    assert m["wave_number_lags"] == pytest.approx(2.0, abs=1e-12)
    assert m["phase_lag_mean"] == pytest.approx(2.0 / 18, abs=1e-12)
