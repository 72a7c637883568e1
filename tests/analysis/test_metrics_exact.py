"""`compute_metrics` on the synthetic travelling-wave gait, every scalar against its
closed form or against the module function that defines it (mutation campaign,
docs/testing.md).

The default gait (`analysis.synthetic_gait.wave_gait`): N = 20 legs, period 38 ticks of
10 ms (T = 0.38 s), stance 19 ticks (duty 0.5), neighbour lag 4 ticks (Δφ = 4/38),
1901 samples (19 s), at the follow-the-leader speed segment/(lag·dt) = 4 mm / 40 ms =
0.1 m/s. So: wave number 19·4/38 = 2, stride 0.1·0.38 = 38 mm (the foothold spacing),
body length 20·4 mm = 80 mm, leg span 76 mm. Times are whole ticks, so these hold to
float rounding (1e-12); the phase boundaries of the wave are whole samples too.
"""

import math

import numpy as np
import pandas as pd
import pytest

from analysis.synthetic_gait import (
    FOOT_RADIUS,
    GRAVITY,
    MASS_C,
    MASS_FOOT,
    MASS_T,
    N_CONTACT,
    _replace,
    wave_gait,
    with_leg_lifted,
    with_leg_lost,
)
from centipede.analysis import compute_metrics
from centipede.analysis.definitions import SERIES
from centipede.analysis.footholds import footholds_under_body
from centipede.analysis.samples import leg_samples
from centipede.analysis.support import body_regions, support_counts, support_histogram
from centipede.analysis.waves import spectral_wave_number, swing_groups

EXACT = 1e-12


@pytest.fixture(scope="module")
def gait():
    tables = wave_gait()
    return tables, *compute_metrics(tables)


def test_window_steps_and_waves_of_the_wave_gait(gait):
    _, m, _ = gait
    assert m["window_start"] == 9.5 and m["window_end"] == 19.0
    assert m["recording_complete"] is True and m["metric_warnings"] == []
    assert m["legs_without_steps"] == []
    assert m["step_period"] == pytest.approx(0.38, abs=EXACT)
    assert m["duty_factor"] == pytest.approx(0.5, abs=EXACT)
    assert m["phase_lag_mean"] == pytest.approx(4 / 38, abs=EXACT)
    assert m["wave_number_lags"] == pytest.approx(2.0, abs=EXACT)
    assert m["wave_number_groups"] == pytest.approx(2.0, abs=EXACT)
    assert m["retrograde_lag_fraction"] == 1.0
    assert m["wave_direction"] == "retrograde"
    # step cycles starting in [9.5, 19): each leg's touchdowns there but its last
    n_cycles = 0
    for i in range(20):
        td = np.arange(4 * i - 38, 1901, 38) * 0.01
        n_cycles += int(((td >= 9.5 - 1e-9) & (td < 19.0 - 0.38 + 1e-9)).sum())
    assert m["n_step_cycles"] == n_cycles


def test_per_sample_means_are_those_of_the_analysis_window(gait):
    """The spectral and group counts, footholds under the body and the support
    counts, each the mean (or min/max) of its per-sample series over t ≥ 9.5 s."""
    tables, m, series = gait
    legs = leg_samples(tables.legs, 20)
    late = legs.t >= 9.5
    stance = legs.phase == 0
    groups, plain = swing_groups(stance)
    assert m["wave_number_spectral"] == pytest.approx(
        spectral_wave_number(stance)[late].mean(), abs=EXACT
    )
    assert m["swing_groups_mean"] == pytest.approx(plain[late].mean(), abs=EXACT)
    under = footholds_under_body(legs.foot_x, legs.contact, 3 * FOOT_RADIUS)
    assert m["footholds_under_body_mean"] == pytest.approx(under.count[late].mean(), abs=EXACT)
    counts = support_counts(legs.contact)
    assert m["support_legs_mean"] == pytest.approx(counts[late].mean(), abs=EXACT)
    assert (m["support_legs_min"], m["support_legs_max"]) == (9, 11)
    assert m["support_histogram"] == support_histogram(counts[late], 20)
    regions = body_regions(20)
    assert m["support_regions"] == regions
    for r, region_legs in regions.items():
        c = support_counts(legs.contact, region_legs)
        assert m[f"support_{r}_mean"] == pytest.approx(c[late].mean(), abs=EXACT)
        assert m[f"support_{r}_min"] == int(c[late].min())
        np.testing.assert_array_equal(series[f"support_{r}"], c)
    assert m["support_duty_ratio"] == pytest.approx(counts[late].mean() / 10, abs=EXACT)
    assert m["support_duty_deviation"] == pytest.approx(abs(counts[late].mean() / 10 - 1))
    spread = np.ptp([2.0, 2.0, spectral_wave_number(stance)[late].mean()])
    assert m["wave_number_spread"] == pytest.approx(spread, abs=1e-9)
    assert m["gait_metrics_consistent"] is True
    np.testing.assert_array_equal(series["t"], legs.t)
    np.testing.assert_array_equal(series["support_legs"], counts)
    np.testing.assert_array_equal(series["swing_groups"], plain)
    np.testing.assert_array_equal(series["wave_number_groups"], groups)
    np.testing.assert_array_equal(series["footholds_under_body"], under.count)
    np.testing.assert_array_equal(series["foothold_spacing"], under.mean_spacing)


def test_footholds_speed_and_lengths_of_the_wave_gait(gait):
    _, m, series = gait
    assert m["foothold_tolerance"] == pytest.approx(3 * FOOT_RADIUS, abs=EXACT)
    assert m["foothold_spacing_mean"] == pytest.approx(0.038, abs=EXACT)
    assert m["foothold_spacing_cv"] == pytest.approx(0.0, abs=1e-9)
    # every follower lands on its leader's foothold, exactly
    assert m["follow_error_mean"] == pytest.approx(0.0, abs=EXACT)
    assert m["follow_error_abs_mean"] == pytest.approx(0.0, abs=EXACT)
    assert m["touchdowns_on_front_foothold"] == 1.0
    assert m["body_length"] == pytest.approx(0.08, abs=EXACT)
    assert m["leg_span"] == pytest.approx(0.076, abs=EXACT)
    assert m["speed"] == pytest.approx(0.1, abs=EXACT)
    assert m["speed_body_lengths_per_s"] == pytest.approx(1.25, abs=EXACT)
    assert m["stride_length"] == pytest.approx(0.038, abs=EXACT)
    assert m["speed_body_lengths_per_cycle"] == pytest.approx(0.475, abs=EXACT)
    assert m["smoothing_window"] == pytest.approx(3.8, abs=EXACT)
    assert m["wave_spacing_ratio"] == pytest.approx(1.0, abs=1e-9)  # 2 · 38 mm / 76 mm
    np.testing.assert_allclose(series["speed"], 0.1, atol=EXACT)
    np.testing.assert_allclose(series["foothold_spacing_smooth"], 0.038, atol=EXACT)
    np.testing.assert_allclose(series["wave_number_groups_smooth"], 2.0, atol=EXACT)
    np.testing.assert_allclose(series["wave_number_lags"], 2.0, atol=EXACT)


def test_footholds_used_in_the_window(gait):
    """Touchdowns (contact) at t ≥ 9.5 s: every leg lands every 38 ticks on a foothold
    38 mm from the last, and all 20 legs share each one; the footholds count the
    distinct positions."""
    tables, m, _ = gait
    legs = leg_samples(tables.legs, 20)
    c = legs.contact
    k, j = np.nonzero(c[1:] & ~c[:-1])
    k = k + 1
    late = legs.t[k] >= 9.5
    x = np.round(legs.foot_x[k[late], j[late]] / 0.038)
    assert m["footholds_used"] == np.unique(x).size
    assert m["touchdowns_per_foothold"] == pytest.approx(late.sum() / np.unique(x).size)


def test_order_and_convergence_of_the_wave_gait(gait):
    """Every pair steps at one lag: R = 1 in every defined cycle, ordered from the first
    one; 50 body cycles of 0.38 s in 19 s, the last one's step cycles incomplete."""
    _, m, series = gait
    assert m["order_parameter_mean"] == 1.0 and m["order_parameter_first"] == 1.0
    assert m["order_cycles"] == 49
    assert 0.5 < m["order_threshold"] < 0.6  # the null's 99 % quantile at N = 20
    assert m["ordered_fraction"] == 1.0 and m["converged"] is True
    assert m["convergence_time"] == 0.0 and m["convergence_cycles"] == 0.0
    assert m["steady_order_time"] == 0.0
    assert m["order_persistence"] == 1.0 and m["order_lapses"] == 0
    assert m["order_longest_lapse"] == 0.0
    defined = series["order_parameter"].notna()
    np.testing.assert_allclose(series["order_parameter"][defined], 1.0, atol=EXACT)
    assert defined.sum() == 49 * 38


def test_validity_of_the_wave_gait(gait):
    """Feet loaded with 10·N_contact = 4 mN each: peak load 4 mN over the weight
    (20·(m_C + m_foot) + 21·m_T)·g = 21.88 mN; feet never slide; no stall, no chatter."""
    _, m, _ = gait
    weight = (20 * (MASS_C + MASS_FOOT) + 21 * MASS_T) * GRAVITY
    assert m["peak_leg_load"] == pytest.approx(10 * N_CONTACT / weight, rel=EXACT)
    assert m["physically_valid"] is True and m["validity_failures"] == []
    assert m["airborne_time"] == 0.0 and m["stall_time"] == 0.0
    assert m["slide_per_stance_max"] == 0.0 and m["chatter_burst_max"] == 0
    assert m["lost_legs"] == [] and m["obstacle_validity"] == []
    assert m["crossed"] is None and m["body_touched_ground"] is False


def test_a_lost_middle_leg_is_skipped_by_the_wave():
    """Leg 10 lost: the pair (9, 11) lags 8/38, so Σ Δφ stays 2 waves over 18 pairs
    (mean lag 2/18); legs 1–9 renumbered as they are, 11–20 as 10–19."""
    m, _ = compute_metrics(with_leg_lost(wave_gait(), 10))
    assert m["lost_legs"] == [10] and m["legs_without_steps"] == []
    assert m["wave_number_lags"] == pytest.approx(2.0, abs=EXACT)
    assert m["phase_lag_mean"] == pytest.approx(2.0 / 18, abs=EXACT)
    assert m["touchdowns_on_front_foothold"] == 1.0
    assert m["converged"] is True and m["metric_warnings"] == []


def test_a_lost_tail_leg_shortens_the_wave():
    """Leg 20 lost: 18 pairs of 4/38, 1.895 waves; the support over 19 working legs."""
    m, _ = compute_metrics(with_leg_lost(wave_gait(), 20))
    assert m["lost_legs"] == [20]
    assert m["wave_number_lags"] == pytest.approx(18 * 4 / 38, abs=EXACT)
    assert m["phase_lag_mean"] == pytest.approx(4 / 38, abs=EXACT)
    assert m["support_duty_ratio"] == pytest.approx(m["support_legs_mean"] / 9.5, abs=EXACT)


def test_a_leg_that_never_steps_leaves_the_waves_undefined():
    m, _ = compute_metrics(with_leg_lifted(wave_gait(), 7))
    assert m["legs_without_steps"] == [7]
    for key in ("wave_number_groups", "wave_number_spectral", "phase_lag_mean", "converged"):
        assert m[key] is None
    assert m["wave_number_lags"] is None and m["wave_direction"] is None
    assert (
        "legs [7] have no complete step cycle in the window: wave numbers, direction and "
        "convergence are undefined" in m["metric_warnings"]
    )


def test_a_run_without_a_config_is_undefined_with_its_reason():
    tables = _replace(wave_gait(n_ticks=101), manifest={})
    m, series = compute_metrics(tables)
    assert m["metric_warnings"] == ["no config (manifest.json): every metric is undefined"]
    assert all(v is None for k, v in m.items() if k != "metric_warnings")
    # no rows, but the documented float columns: its metrics.parquet has their schema
    assert series.empty and list(series.columns) == list(SERIES)
    assert (series.dtypes == np.float64).all()


def test_a_config_without_the_stroke_leaves_order_undefined():
    tables = wave_gait(n_ticks=401)
    cfg = {**tables.config, "controller": {}}
    m, series = compute_metrics(_replace(tables, manifest={**tables.manifest, "config": cfg}))
    assert m["metric_warnings"] == [
        "order and convergence undefined: the config lacks x_pep, x_aep or the segment",
        "physical validity undefined: the config lacks masses or speeds",
    ]
    assert m["physically_valid"] is None and m["stall_time"] is None
    assert m["order_cycles"] == 0 and m["order_threshold"] is None
    assert m["converged"] is None and m["order_parameter_mean"] is None
    assert series["order_parameter"].isna().all()
    assert m["wave_number_lags"] == pytest.approx(2.0, abs=EXACT)  # the waves stay


def test_metrics_are_pure_numbers_and_undefined_is_none():
    m, _ = compute_metrics(wave_gait(n_ticks=401))
    for key, value in m.items():
        assert not (isinstance(value, float) and math.isnan(value)), key
    assert isinstance(m["n_step_cycles"], int) and isinstance(m["footholds_used"], int)
    assert isinstance(pd.Series(m["support_histogram"]).sum(), float)
