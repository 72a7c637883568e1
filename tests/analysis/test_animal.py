"""The animal search's objective (`centipede.analysis.animal`) on hand-made summaries.

The numbers are the definition's: W = 2 and BLC = 0.41 is the animal (D = 0); the
model's default gait (W 4.18, BLC 0.199, docs/gait.md §3) is D = √(1.09² + 0.515²) =
1.205. The property the search needs — any inadmissible run (invalid, prograde,
disordered, diverged, without the metrics) scores worse than every admissible one —
is checked over drawn gaits, W and BLC far beyond anything the design produced.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

from centipede.analysis.animal import (
    CAP,
    INVALID_OFFSET,
    TARGET_BLC,
    TARGET_WAVES,
    admissible,
    animal_distance,
)
from experiments.run import _objective


def gait(w: float | None = 2.0, blc: float | None = 0.41, **over: object) -> dict:
    """An admissible summary with wave number ``w`` and speed ``blc``, then ``over``."""
    s: dict[str, object] = {
        "status": "ok",
        "physically_valid": True,
        "wave_direction": "retrograde",
        "converged": True,
        "wave_number_lags": w,
        "speed_body_lengths_per_cycle": blc,
    }
    return {**s, **over}


def test_the_animal_is_at_zero_and_the_default_gait_at_its_relative_errors():
    assert animal_distance(gait(TARGET_WAVES, TARGET_BLC)) == 0.0
    expect = math.hypot((4.18 - 2.0) / 2.0, (0.199 - 0.41) / 0.41)
    assert animal_distance(gait(4.18, 0.199)) == pytest.approx(expect, rel=1e-12)
    assert expect == pytest.approx(1.205, abs=5e-4)
    # each relative error weighs the same: a 50 % miss of either is 0.5
    assert animal_distance(gait(3.0, 0.41)) == pytest.approx(0.5)
    assert animal_distance(gait(2.0, 0.205)) == pytest.approx(0.5)


@pytest.mark.parametrize(
    "over",
    [
        {"physically_valid": False},
        {"physically_valid": None},  # not judged
        {"wave_direction": "direct"},  # prograde
        {"wave_direction": None},
        {"converged": False},  # a disordered pattern
        {"status": "diverged"},
        {"status": "interrupted"},
    ],
)
def test_an_inadmissible_run_at_the_target_scores_worse_than_the_capped_worst(over):
    s = gait(**over)
    assert not admissible(s)
    assert animal_distance(s) == INVALID_OFFSET  # its D is 0, the offset alone
    assert animal_distance(s) > animal_distance(gait(1e6, 1e6)) == CAP


@pytest.mark.parametrize("w, blc", [(None, 0.41), (2.0, None), (math.nan, 0.41), ("x", 0.41)])
def test_a_run_without_the_metrics_scores_the_worst(w, blc):
    assert animal_distance(gait(w, blc)) == INVALID_OFFSET + CAP
    assert animal_distance({}) == INVALID_OFFSET + CAP


def test_summary_parquet_rows_score_as_their_json():
    """The reports recompute the objective from summary.parquet's rows (numpy bools,
    pandas' NA for "not judged"): the same numbers as the runs' summary.json gave."""
    rows = pd.DataFrame(
        {
            "status": ["ok", "ok"],
            "physically_valid": pd.array([True, pd.NA], dtype="boolean"),
            "wave_direction": ["retrograde", "retrograde"],
            "converged": pd.array([True, True], dtype="boolean"),
            "wave_number_lags": [3.0, 3.0],
            "speed_body_lengths_per_cycle": [0.41, 0.41],
        }
    ).to_dict("records")
    assert [animal_distance(r) for r in rows] == [0.5, INVALID_OFFSET + 0.5]
    assert animal_distance(gait(3.0, 0.41, physically_valid=np.bool_(True))) == 0.5


def test_the_task_returns_the_composite_when_it_is_the_objective():
    assert _objective(gait(3.0, 0.41), "animal_distance") == 0.5
    assert _objective(gait(3.0, 0.41), "wave_number_lags") == 3.0


finite = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False)
spoilers = st.sampled_from(
    [
        {"physically_valid": False},
        {"wave_direction": "direct"},
        {"converged": False},
        {"status": "diverged"},
        {"wave_number_lags": None},
    ]
)


@given(finite, finite, finite, finite, spoilers)
def test_every_inadmissible_run_is_worse_than_every_admissible_one(w1, b1, w2, b2, spoil):
    good, bad = gait(w1, b1), gait(w2, b2, **spoil)
    assert 0.0 <= animal_distance(good) <= CAP < animal_distance(bad) <= INVALID_OFFSET + CAP
