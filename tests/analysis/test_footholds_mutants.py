"""Exact footholds, spacings and follow errors on hand-made positions (issue 15,
mutants). Positions are binary fractions (0.125, 0.25, …) so that a distance equal to
the tolerance is exactly equal and the means are exact.
"""

import math

import numpy as np
import pandas as pd

from centipede.analysis.footholds import (
    FOOTHOLD_TOLERANCE_RADII,
    follow_errors,
    foothold_tolerance,
    footholds,
    footholds_under_body,
    group_positions,
)


def test_tolerance_is_three_foot_radii():
    assert FOOTHOLD_TOLERANCE_RADII == 3.0
    assert foothold_tolerance(0.25e-3) == 0.75e-3


def test_group_positions_labels_by_x_and_joins_at_the_tolerance():
    """Sorted 0, 0.25, 0.5, 1, 1.5, 2.5 with tolerance 0.5: gaps 0.25, 0.25, 0.5
    (equal: joined), 0.5 (joined), 1 (split): labels 0 ×5 and 1, given back in the input
    order."""
    x = np.array([1.5, 0.0, 2.5, 0.5, 1.0, 0.25])
    assert group_positions(x, 0.5).tolist() == [0, 0, 1, 0, 0, 0]
    assert group_positions(x, 0.4).tolist() == [2, 0, 3, 0, 1, 0]  # 0.5 gaps split
    assert group_positions(np.zeros(0), 0.5).size == 0


def test_footholds_table_of_hand_made_touchdowns():
    """Tolerance 0.25: 0, 0.125, 0.25 (legs 1, 2, 2) one foothold at mean 0.125;
    1.0 (leg 3) and 2.0 (leg 3) apart."""
    td = pd.DataFrame(
        {
            "t": [0.5, 0.0, 1.0, 0.2, 0.7],
            "leg": [2, 1, 2, 3, 3],
            "foot_x": [0.125, 0.0, 0.25, 2.0, 1.0],
        }
    )
    got = footholds(td, 0.25)
    assert list(got.columns) == ["x", "touchdowns", "legs", "t_first", "t_last"]
    assert got.index.tolist() == [0, 1, 2]
    assert got["x"].tolist() == [0.125, 1.0, 2.0]
    assert got["touchdowns"].tolist() == [3, 1, 1] and got["legs"].tolist() == [2, 1, 1]
    assert got["t_first"].tolist() == [0.0, 0.7, 0.2]
    assert got["t_last"].tolist() == [1.0, 0.7, 0.2]


def test_footholds_under_body_per_sample():
    """Tolerance 0.25, four legs. Sample 0: feet at 1.5, 0, 0.125, 3 → footholds
    {0, 0.125} (centre 0.0625), 1.5, 3: spacings 1.4375, 1.5, mean 1.46875. Sample 1:
    one foot, at 3.125 (within the tolerance of sample 0's last foothold: samples are
    never joined). Sample 2: no foot down. Sample 3: 0, 0.25, 0.5 (gaps equal to the
    tolerance: one foothold, centre 0.25) and 1: one spacing 0.75."""
    foot_x = np.array(
        [[1.5, 0.0, 0.125, 3.0], [3.125, 9.0, 9.0, 9.0], [0.0] * 4, [0.0, 0.25, 0.5, 1.0]]
    )
    contact = np.array([[True] * 4, [True, False, False, False], [False] * 4, [True] * 4])
    got = footholds_under_body(foot_x, contact, 0.25)
    assert got.count.tolist() == [3, 1, 0, 2]
    assert np.array_equal(got.mean_spacing, [1.46875, math.nan, math.nan, 0.75], equal_nan=True)
    assert got.spacing.tolist() == [1.4375, 1.5, 0.75] and got.row.tolist() == [0, 0, 3]
    none = footholds_under_body(np.zeros((2, 3)), np.zeros((2, 3), bool), 0.25)
    assert none.count.tolist() == [0, 0] and np.isnan(none.mean_spacing).all()
    assert none.spacing.size == 0


def _legs():
    """Samples at 0, 10, 20 ms; three legs. Leg 1 in contact at 10 ms at 0.25; leg 2
    off the ground at 20 ms."""
    t = np.array([0.0, 0.01, 0.02])
    foot_x = np.array([[0.0, 0.0, 0.0], [0.25, 0.5, 0.0], [0.25, 0.5, 0.75]])
    contact = np.array([[True, True, True], [True, True, False], [True, False, True]])
    td = pd.DataFrame({"t": [0.01, 0.01, 0.02], "leg": [1, 2, 3], "foot_x": [0.25, 0.375, 0.75]})
    return td, foot_x, contact, t


def test_follow_error_against_the_leg_in_front_at_the_touchdown_sample():
    """Leg 1 (the head) has no leg in front: left out. Leg 2 lands at 0.375, 0.125
    against leg 1's foot at 0.25: 0.375 − 0.25 = +0.125 (landed ahead). Leg 3 lands while
    leg 2 is lifted: undefined."""
    td, foot_x, contact, t = _legs()
    got = follow_errors(td, foot_x, contact, t)
    assert list(got.columns) == ["t", "leg", "foot_x", "front_leg", "front_in_contact", "error"]
    assert got.index.tolist() == [0, 1] and got["leg"].tolist() == [2, 3]
    assert got["front_leg"].tolist() == [1, 2]
    assert got["front_in_contact"].tolist() == [True, False]
    assert got["error"].iloc[0] == 0.125 and math.isnan(got["error"].iloc[1])


def test_follow_error_with_the_controller_s_leg_in_front():
    """Leg 2 lost: leg 3 follows leg 1 (0-based 0) and leg 2 has none (−1). Leg 3 lands
    at 0.75, leg 1's foot is at 0.25 at 20 ms: error 0.5."""
    td, foot_x, contact, t = _legs()
    front = np.tile([-1, -1, 0], (3, 1))
    got = follow_errors(td, foot_x, contact, t, front)
    assert got["leg"].tolist() == [3] and got["front_leg"].tolist() == [1]
    assert got["front_in_contact"].tolist() == [True] and got["error"].tolist() == [0.5]
    assert got.index.tolist() == [0]
