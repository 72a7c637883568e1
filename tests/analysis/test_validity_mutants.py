"""Exact values of every validity criterion on hand-made signals (issue 15, mutants).

Ten samples at 10 ms (t = 0 … 90 ms) on two legs, small enough that each number is
counted by hand; the 1 s stall window then spans the whole recording at every sample,
so the window speed is (x_end − x_start) / 90 ms everywhere: all samples stall or none.
"""

import math

import numpy as np
import pandas as pd
import pytest

from centipede.analysis.validity import (
    VALIDITY_KEYS,
    ValiditySignals,
    body_force_per_sample,
    body_weight,
    chatter_burst,
    chatter_times,
    metric_agreement,
    stance_slides,
    validity_metrics,
)

DT = 0.01
T = np.arange(10) * DT
# leg 1 loaded at 0 and 5–7 ms·10, leg 2 at the last sample only; the body at sample 3:
# airborne (no foot, no body point loaded) at samples 1, 2, 4, 8.
FORCE = np.array([[1, 0, 0, 0, 0, 1, 1, 1, 0, 0], [0, 0, 0, 0, 0, 0, 0, 0, 0, 4]], float).T
BODY = np.array([0, 0, 0, 5, 0, 0, 0, 0, 0, 0], float)
# stances of ≥ 2 samples: leg 1 over samples 5–7, leg 2 over 1–3 (leg 1's sample 0
# and leg 2's sample 9 are stances of one sample: no slide)
CONTACT = np.array(
    [[1, 0, 0, 0, 0, 1, 1, 1, 0, 0], [0, 1, 1, 1, 0, 0, 0, 0, 0, 1]], bool
).T
FOOT_X = np.array(
    [[0, 0, 0, 0, 0, 0.0, 5e-4, -1e-3, 0, 0], [0, 0, 2e-4, 4e-4, 0, 0, 0, 0, 0, 0]]
).T
NO_EVENTS = pd.DataFrame({"t": [], "leg": [], "rule": []})


def _signals(**changes) -> ValiditySignals:
    base = {
        "t": T,
        "foot_force": FORCE,
        "contact": CONTACT,
        "foot_x": FOOT_X,
        "body_force": BODY,
        "centroid": 0.1 * T,
        "weight": 2.0,
        "v_ref": 0.04,
        "tolerance": 9e-4,
        "dt": DT,
        "events": NO_EVENTS,
    }
    return ValiditySignals(**{**base, **changes})


def _alternations(n: int, leg: int = 1) -> pd.DataFrame:
    """n B1/B2 alternations on ``leg``, 5 ms apart, from t = 0."""
    return pd.DataFrame(
        {"t": DT / 2 * np.arange(n + 1), "leg": leg, "rule": (["B2", "B1"] * n)[: n + 1]}
    )


def test_every_criterion_counted_by_hand():
    """Airborne samples 1, 2, 4, 8: 40 ms in three spells, the longest 20 ms. Peak load
    4 N / 2 N = 2 body weights, exactly the bound (valid). Slides |−1 − 0| mm (leg 1,
    beyond the 0.9 mm tolerance) and |0.4 − 0| mm (leg 2): half the stances slip. Foot
    speeds between samples both in contact: 0.2, 0.2 (leg 2), 0.5, 1.5 mm per 10 ms;
    their 95th percentile (linear) 0.05 + 0.85·0.1 = 0.135 m/s. The body walks at
    0.1 m/s, over ¼·40 mm/s: no stall."""
    m = validity_metrics(_signals(), 0.0, T[-1])
    assert set(m) == set(VALIDITY_KEYS)
    assert m["airborne_time"] == pytest.approx(0.04, abs=1e-15)
    assert m["airborne_longest"] == pytest.approx(0.02, abs=1e-15)
    assert m["airborne_intervals"] == 3
    assert m["peak_leg_load"] == 2.0
    assert m["slide_per_stance_mean"] == pytest.approx(7e-4, rel=1e-12)
    assert m["slide_per_stance_max"] == pytest.approx(1e-3, rel=1e-12)
    assert m["slipping_stance_fraction"] == 0.5
    assert m["stance_foot_speed_p95"] == pytest.approx(0.135, rel=1e-12)
    assert m["stall_time"] == 0.0 and m["stall_longest"] == 0.0
    assert m["chatter_burst_max"] == 0 and m["chatter_alternations"] == 0
    assert m["validity_failures"] == ["airborne", "stance_slip"]
    assert m["physically_valid"] is False


def test_a_standing_body_stalls_at_every_sample_of_the_stretch():
    """A centroid that does not move: window speed 0 < 10 mm/s at all ten samples
    (100 ms, one spell); only the samples in [t_from, t_to] count (both ends in)."""
    m = validity_metrics(_signals(centroid=np.full(10, 0.3)), 0.0, T[-1])
    assert m["stall_time"] == pytest.approx(0.1, abs=1e-15)
    assert m["stall_longest"] == pytest.approx(0.1, abs=1e-15)
    assert m["validity_failures"] == ["airborne", "stance_slip", "stall"]
    inner = validity_metrics(_signals(centroid=np.full(10, 0.3)), T[1], T[8])
    assert inner["stall_time"] == pytest.approx(0.08, abs=1e-15)


def test_the_stretch_keeps_its_end_samples():
    """[t_from, t_to] is closed: the last sample (leg 2's 4 N) belongs to a stretch that
    ends at it, and sample 8 (airborne) to one that starts at it."""
    assert validity_metrics(_signals(), 0.0, T[-1])["peak_leg_load"] == 2.0
    assert validity_metrics(_signals(), 0.0, T[8])["peak_leg_load"] == 0.5
    late = validity_metrics(_signals(), T[8], T[-1])
    assert late["airborne_time"] == pytest.approx(0.01) and late["airborne_intervals"] == 1


def test_a_load_over_two_body_weights_fails():
    m = validity_metrics(_signals(weight=1.99), 0.0, T[-1])
    assert m["peak_leg_load"] == pytest.approx(4 / 1.99, rel=1e-12)
    assert m["validity_failures"] == ["airborne", "peak_leg_load", "stance_slip"]


def test_a_clean_stretch_is_valid_and_without_stances_slip_is_not_judged():
    """Every foot loaded, none ever in contact for two samples (contact all False):
    the slide keys are undefined and slip passes; nothing else fails."""
    m = validity_metrics(
        _signals(foot_force=np.ones((10, 2)), contact=np.zeros((10, 2), bool)), 0.0, T[-1]
    )
    assert m["airborne_time"] == 0.0 and m["airborne_longest"] == 0.0
    assert m["airborne_intervals"] == 0
    assert m["slide_per_stance_mean"] is None and m["slide_per_stance_max"] is None
    assert m["slipping_stance_fraction"] is None and m["stance_foot_speed_p95"] is None
    assert m["physically_valid"] is True and m["validity_failures"] == []


def test_without_masses_validity_is_undefined_but_failures_are_listed():
    m = validity_metrics(_signals(weight=math.nan), 0.0, T[-1])
    assert m["peak_leg_load"] is None
    assert m["physically_valid"] is None
    assert m["validity_failures"] == ["airborne", "stance_slip"]


def test_an_empty_stretch_has_every_key_undefined():
    m = validity_metrics(_signals(), 0.2, 0.3)
    assert m == {**dict.fromkeys(VALIDITY_KEYS), "validity_failures": []}


@pytest.mark.parametrize("n, valid", [(10, True), (11, False)])
def test_a_burst_of_ten_alternations_is_the_most_allowed(n, valid):
    """n alternations 5 ms apart on leg 1 (all within one second): burst n."""
    ones = np.ones((10, 2))
    m = validity_metrics(
        _signals(foot_force=ones, contact=np.zeros((10, 2), bool), events=_alternations(n)),
        0.0,
        T[-1],
    )
    assert m["chatter_burst_max"] == n and m["chatter_alternations"] == n
    assert m["physically_valid"] is valid
    assert m["validity_failures"] == ([] if valid else ["edge_chatter"])


def test_body_weight_of_each_mass():
    """m·g with N = 3 legs: 3·(m_c + m_foot) + 4·m_t, distinct masses so each term
    counts; a config without the masses has no weight."""
    cfg = {
        "robot": {"n_legs": 3, "mass_c": 1.0, "mass_foot": 0.5, "mass_t": 0.25},
        "sim": {"gravity": 2.0},
    }
    assert body_weight(cfg) == (3 * 1.5 + 4 * 0.25) * 2.0
    assert math.isnan(body_weight({"robot": {"n_legs": 3}, "sim": {"gravity": 2.0}}))
    assert math.isnan(body_weight({}))


def test_body_force_is_the_largest_point_at_each_leg_sample():
    body = pd.DataFrame({"t": [0.0, 0.0, 0.02, 0.03], "normal_force": [1.0, 3.0, 2.0, 9.0]})
    t = np.array([0.0, 0.01, 0.02])
    assert body_force_per_sample(body, t).tolist() == [3.0, 0.0, 2.0]
    empty = pd.DataFrame({"t": [], "normal_force": []})
    assert body_force_per_sample(empty, t).tolist() == [0.0, 0.0, 0.0]


def test_stance_slides_per_leg_in_leg_order():
    """Leg 1 then leg 2; a one-sample stance has no slide; |x_end − x_start| only."""
    assert stance_slides(CONTACT, FOOT_X).tolist() == pytest.approx([1e-3, 4e-4], rel=1e-12)


def test_chatter_times_ignore_legs_outside_the_robot_and_keep_both_bounds():
    """Events out of order; legs 0 and 3 do not exist on a two-leg robot; the later
    transition exactly at t_from or at t_to counts."""
    ev = pd.DataFrame(
        {
            "t": [0.105, 0.1, 0.0, 0.005, 0.0, 0.005, 0.2, 0.21],
            "leg": [2, 2, 0, 0, 3, 3, 1, 1],
            "rule": ["B1", "B2", "B2", "B1", "B2", "B1", "B1", "B2"],
        }
    )
    times = chatter_times(ev, 2, 0.105, 0.21)
    assert times[0].tolist() == [0.21] and times[1].tolist() == [0.105]
    assert len(times) == 2


def test_chatter_burst_is_the_largest_of_any_leg():
    assert chatter_burst([np.array([0.0, 0.1, 0.2]), np.array([0.0, 0.1])]) == 3
    assert chatter_burst([np.array([0.0, 0.1]), np.array([0.0, 0.1, 0.2]), np.zeros(0)]) == 3


def test_metric_agreement_at_its_bounds():
    """A spread of exactly 1 wave is consistent; an undefined ratio or no wave number
    leaves consistency undefined."""
    at = metric_agreement([4.0, 5.0, 4.5], 1.125)
    assert at["wave_number_spread"] == 1.0 and at["support_duty_deviation"] == 0.125
    assert at["gait_metrics_consistent"] is True
    assert metric_agreement([4.0, 5.0, 4.5], 0.875)["gait_metrics_consistent"] is True
    none = metric_agreement([4.0, 4.5], None)
    assert none["support_duty_deviation"] is None and none["wave_number_spread"] == 0.5
    assert none["gait_metrics_consistent"] is None
    empty = metric_agreement([], 1.0)
    assert empty["wave_number_spread"] is None and empty["gait_metrics_consistent"] is None
