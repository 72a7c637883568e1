"""`centipede.analysis.gait` on hand-made event tables of two legs (mutation campaign,
docs/testing.md). Times are binary fractions of a second, so every period, lag and
stance below is exact."""

import math

import numpy as np
import pandas as pd
import pytest

from centipede.analysis.gait import (
    circular_mean,
    gait_events,
    liftoff_times,
    step_cycles,
    touchdown_times,
)
from centipede.analysis.samples import LegSamples


def _events() -> pd.DataFrame:
    """Leg 1 touches down at 0.5, 1.5, 2.5 s and lifts off at 1.0 and 2.5 s (the
    second lift-off on the next touchdown: no stance inside that cycle); leg 2 touches
    down at 2.25 and 3.25 s and lifts off at 2.75 s."""
    rows = [
        (0.5, 1, 1, 0),
        (1.0, 1, 0, 1),
        (1.5, 1, 2, 0),
        (2.25, 2, 2, 0),
        (2.5, 1, 0, 1),
        (2.5, 1, 2, 0),
        (2.75, 2, 0, 1),
        (3.25, 2, 2, 0),
    ]
    return pd.DataFrame(rows, columns=["t", "leg", "from", "to"])


def test_touchdown_and_liftoff_times_per_leg():
    td, lo = touchdown_times(_events(), 2), liftoff_times(_events(), 2)
    assert len(td) == 2 and len(lo) == 2
    np.testing.assert_array_equal(td[0], [0.5, 1.5, 2.5])
    np.testing.assert_array_equal(td[1], [2.25, 3.25])
    np.testing.assert_array_equal(lo[0], [1.0, 2.5])
    np.testing.assert_array_equal(lo[1], [2.75])


def test_step_cycles_of_hand_made_events():
    """Leg 1's cycles from 0.5 and 1.5 s (T = 1 s); leg 2 first touches down 1.75 s
    after 0.5 s, so Δφ = 1.75 mod 1 = 0.75 (the lag is a phase, in [0, 1)); the cycle
    from 1.5 s ends at a lift-off exactly on its next touchdown: no stance (NaN)."""
    nan = math.nan
    expected = pd.DataFrame(
        {
            "leg": np.array([1, 1, 2], dtype=np.int64),
            "t": [0.5, 1.5, 2.25],
            "period": [1.0, 1.0, 1.0],
            "lag": [0.75, 0.75, nan],
            "stance": [0.5, nan, 0.5],
            "duty_factor": [0.5, nan, 0.5],
        }
    )
    pd.testing.assert_frame_equal(step_cycles(_events(), 2), expected)


def test_step_cycles_start_in_the_half_open_interval():
    """[1.5, 2.25): leg 1's cycle starting on t_from is in, leg 2's on t_to is out."""
    out = step_cycles(_events(), 2, t_from=1.5, t_to=2.25)
    assert out[["leg", "t"]].to_numpy().tolist() == [[1, 1.5]]
    assert out.index.tolist() == [0]


def test_step_cycles_of_no_legs_have_the_documented_float_columns():
    out = step_cycles(_events(), 0)
    assert list(out.columns) == ["leg", "t", "period", "lag", "stance", "duty_factor"]
    assert len(out) == 0 and all(d == np.float64 for d in out.dtypes)


def test_contact_events_carry_the_foot_position_and_no_index_column():
    """Two legs over three samples: leg 1 lifts off at 0.25 s, leg 2 touches down at
    0.5 s; each event has the foot position at its (first new) sample."""
    contact = np.array([[True, False], [False, False], [False, True]])
    samples = LegSamples(
        t=np.array([0.0, 0.25, 0.5]),
        phase=np.zeros((3, 2), dtype=np.int8),
        wait=np.zeros((3, 2), dtype=bool),
        contact=contact,
        foot_x=np.array([[0.0, 1.0], [0.5, 1.5], [0.75, 1.75]]),
        foot_z=np.array([[0.0, 0.125], [0.25, 0.375], [0.5, 0.625]]),
        normal_force=np.zeros((3, 2)),
        lost=np.zeros((3, 2), dtype=bool),
    )
    out = gait_events(samples, pd.DataFrame(), "contact")
    expected = pd.DataFrame(
        {
            "t": [0.25, 0.5],
            "leg": np.array([1, 2], dtype=np.int64),
            "kind": ["liftoff", "touchdown"],
            "foot_x": [0.5, 1.75],
            "foot_z": [0.25, 0.625],
        }
    )
    pd.testing.assert_frame_equal(out, expected)
    with pytest.raises(ValueError, match="signal must be 'phase' or 'contact'"):
        gait_events(samples, pd.DataFrame(), "force")


def test_circular_mean_of_half_a_cycle_wraps_to_minus_half():
    """Δφ = ½ is ambiguous in sign; [−½, ½) puts it at −½ (np.angle gives π − 1e-16,
    which the + ½ rounds to exactly 1 before the mod)."""
    assert circular_mean(np.array([0.5])) == -0.5
