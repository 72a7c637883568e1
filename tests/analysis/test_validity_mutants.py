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
    CHATTER_INTERVAL,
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
BODY = np.array([0, 0, 0, 0.5, 0, 0, 0, 0, 0, 0], float)  # 0.5 N: under 1 N, still a touch
# stances of ≥ 2 samples: leg 1 over samples 5–7, leg 2 over 1–2 (leg 1's sample 0
# and leg 2's sample 9 are stances of one sample: no slide)
CONTACT = np.array([[1, 0, 0, 0, 0, 1, 1, 1, 0, 0], [0, 1, 1, 0, 0, 0, 0, 0, 0, 1]], bool).T
FOOT_X = np.array(
    [[0, 0, 0, 0, 0, 2e-3, 2.5e-3, 1e-3, 0, 0], [0, 1e-3, 1.2e-3, 0, 0, 0, 0, 0, 0, 0]]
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
    4 N / 2 N = 2 body weights, exactly the bound (valid). Slides |1 − 2| mm (leg 1,
    beyond the 0.9 mm tolerance) and |1.2 − 1| mm (leg 2, a stance of two samples):
    half the stances slip. Foot speeds between samples both in contact: 0.2 (leg 2),
    0.5, 1.5 mm per 10 ms; their 95th percentile (linear) 0.05 + 0.9·0.1 = 0.14 m/s.
    The body walks at 0.1 m/s, over ¼·40 mm/s: no stall."""
    m = validity_metrics(_signals(), 0.0, T[-1])
    assert set(m) == set(VALIDITY_KEYS)
    assert m["airborne_time"] == pytest.approx(0.04, abs=1e-15)
    assert m["airborne_longest"] == pytest.approx(0.02, abs=1e-15)
    assert m["airborne_intervals"] == 3
    assert m["peak_leg_load"] == 2.0
    assert m["slide_per_stance_mean"] == pytest.approx(6e-4, rel=1e-12)
    assert m["slide_per_stance_max"] == pytest.approx(1e-3, rel=1e-12)
    assert m["slipping_stance_fraction"] == 0.5
    assert m["stance_foot_speed_p95"] == pytest.approx(0.14, rel=1e-12)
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


def test_without_a_reference_speed_the_stall_is_not_judged():
    """A config without a controller section has no V_stance·L̄ (NaN). A standing body
    must not then pass as "never stalled" (NaN compares False): the stall keys are
    undefined, and a stretch that passes everything else is not judged valid."""
    clean = {"foot_force": np.ones((10, 2)), "contact": np.zeros((10, 2), bool)}
    standing = validity_metrics(
        _signals(**clean, centroid=np.full(10, 0.3), v_ref=math.nan), 0.0, T[-1]
    )
    assert standing["stall_time"] is None and standing["stall_longest"] is None
    assert standing["physically_valid"] is None and standing["validity_failures"] == []
    judged = validity_metrics(_signals(**clean, centroid=np.full(10, 0.3)), 0.0, T[-1])
    assert judged["physically_valid"] is False and judged["validity_failures"] == ["stall"]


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
    assert math.isnan(body_weight({"robot": cfg["robot"]}))
    assert math.isnan(body_weight({}))


def test_body_force_is_the_largest_point_at_each_leg_sample():
    body = pd.DataFrame({"t": [0.0, 0.0, 0.02, 0.03], "normal_force": [1.0, 3.0, 2.0, 9.0]})
    t = np.array([0.0, 0.01, 0.02])
    assert body_force_per_sample(body, t).tolist() == [3.0, 0.0, 2.0]
    empty = pd.DataFrame({"t": [], "normal_force": []})
    assert body_force_per_sample(empty, t).tolist() == [0.0, 0.0, 0.0]


def test_stance_slides_per_leg_in_leg_order():
    """Leg 1 then leg 2; a one-sample stance has no slide; |x_end − x_start| only."""
    assert stance_slides(CONTACT, FOOT_X).tolist() == pytest.approx([1e-3, 2e-4], rel=1e-12)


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
    assert metric_agreement([4.0, 4.5], 0.8)["gait_metrics_consistent"] is False
    assert metric_agreement([4.0, 5.5], 1.0)["gait_metrics_consistent"] is False
    empty = metric_agreement([], 1.0)
    assert empty["wave_number_spread"] is None and empty["gait_metrics_consistent"] is None


def test_chatter_needs_b1_and_b2_in_turn_and_the_later_one_in_the_stretch():
    """Leg 1: B2 → B1 exactly 20 ms apart (0 → 0.02 s, not under 20 ms; 0.02 − 0 is
    0.02 to the bit, unlike most sums of decimals), A2 → B1 and B1 → A2 → B2 5 ms apart
    (not B1/B2 in turn), B2 → B1 at 0.5 s, before the stretch [0.6, 1] s, and B1 → B2
    at 0.7 → 0.705 s (counts). Leg 2: B1 → C1 → B2 (0.8 s)."""
    ev = pd.DataFrame(
        {
            "t": [0.0, 0.02, 0.05, 0.055, 0.1, 0.105, 0.11, 0.5, 0.505, 0.7, 0.705]
            + [0.8, 0.805, 0.81],
            "leg": [1] * 11 + [2] * 3,
            "rule": ["B2", "B1", "A2", "B1", "B1", "A2", "B2", "B2", "B1", "B1", "B2"]
            + ["B1", "C1", "B2"],
        }
    )
    assert 0.02 - 0.0 == CHATTER_INTERVAL
    times = chatter_times(ev, 2, 0.6, 1.0)
    assert times[0].tolist() == [0.705] and times[1].size == 0
    assert chatter_times(ev, 2, 0.0, 1.0)[0].tolist() == [0.505, 0.705]


def test_a_slide_of_exactly_the_tolerance_holds_the_foothold():
    tolerance = abs(FOOT_X[7, 0] - FOOT_X[5, 0])  # leg 1's slide, to the last bit
    m = validity_metrics(_signals(tolerance=tolerance), 0.0, T[-1])
    assert m["slipping_stance_fraction"] == 0.0
    assert m["validity_failures"] == ["airborne"]


def test_a_window_speed_of_exactly_a_quarter_of_the_reference_is_no_stall():
    """Ten samples: every 1 s window is the whole recording, speed (x_end − x_start) /
    90 ms at every sample; a reference four times that is not stalled."""
    centroid = np.linspace(0.0, 9e-4, 10)
    v = (centroid[-1] - centroid[0]) / (T[-1] - T[0])
    m = validity_metrics(_signals(centroid=centroid, v_ref=4 * v), 0.0, T[-1])
    assert m["stall_time"] == 0.0


def test_a_stall_after_walking_is_measured_from_where_it_starts():
    """3 s at 10 ms; the body walks at 0.1 m/s until 1 s, then stands. The centred 1 s
    window's speed is 0.1·(1.5 − t) m/s for t ∈ [0.5, 1.5] and 0 after: below
    ¼·42 mm/s = 10.5 mm/s from t = 1.40 s (10 mm/s) on; 1.39 s gives 11 mm/s. 160
    stalled samples, one spell: 1.6 s."""
    t = np.arange(300) * DT
    s = ValiditySignals(
        t=t,
        foot_force=np.ones((300, 1)),
        contact=np.zeros((300, 1), bool),
        foot_x=np.zeros((300, 1)),
        body_force=np.zeros(300),
        centroid=0.1 * np.minimum(t, 1.0),
        weight=2.0,
        v_ref=0.042,
        tolerance=9e-4,
        dt=DT,
        events=NO_EVENTS,
    )
    m = validity_metrics(s, 0.0, t[-1])
    assert m["stall_time"] == pytest.approx(1.6, abs=1e-12)
    assert m["stall_longest"] == pytest.approx(1.6, abs=1e-12)


def test_one_slipping_stance_in_twenty_is_the_most_allowed():
    """Leg 1 in 20 stances of two samples; one (the 20th) slides 1 mm: 1/20 = 5 %, the
    bound (valid); two of twenty fail."""
    contact = np.zeros((60, 2), bool)
    contact[:, 0] = np.tile([True, True, False], 20)
    t = np.arange(60) * DT

    def fraction(slipping: int) -> dict:
        foot_x = np.zeros((60, 2))
        for k in range(slipping):
            foot_x[3 * k + 1, 0] = 1e-3
        return validity_metrics(
            ValiditySignals(
                t,
                np.ones((60, 2)),
                contact,
                foot_x,
                np.zeros(60),
                0.1 * t,
                2.0,
                0.04,
                9e-4,
                DT,
                NO_EVENTS,
            ),
            0.0,
            t[-1],
        )

    one, two = fraction(1), fraction(2)
    assert one["slipping_stance_fraction"] == 0.05 and one["physically_valid"] is True
    assert two["slipping_stance_fraction"] == 0.1
    assert two["validity_failures"] == ["stance_slip"]
