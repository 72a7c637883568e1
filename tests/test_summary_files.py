"""`summarize_files` on hand-written Parquet files whose every answer is known
(mutation campaign, docs/testing.md): exact values, no simulation."""

import json

import pandas as pd
import pytest

from centipede.controller import RULES
from centipede.summary import summarize_files


def _write(run_dir, legs: dict, body: dict, rules: list[str]) -> None:
    run_dir.mkdir()
    pd.DataFrame(legs).to_parquet(run_dir / "legs.parquet", index=False)
    pd.DataFrame(body).to_parquet(run_dir / "body.parquet", index=False)
    pd.DataFrame({"rule": pd.Series(rules, dtype=str)}).to_parquet(
        run_dir / "events.parquet", index=False
    )


def test_summary_of_known_tables(tmp_path):
    """Three leg samples with 1, 2 and 0 legs in contact (min 0, mean 1); the C
    centroid at x = 2 m at t = 0.5 s and 6 m at t = 2.5 s (the T points elsewhere, to
    show only C counts): distance 4 m over 2 s, 2 m/s; sim_time the last body time."""
    _write(
        tmp_path / "run",
        legs={
            "t": [0.0, 0.0, 1.0, 1.0, 2.0, 2.0],
            "contact": [True, False, True, True, False, False],
        },
        body={
            "t": [0.5, 0.5, 0.5, 2.5, 2.5, 2.5],
            "point": ["C", "T", "C", "C", "T", "C"],
            "x": [1.0, 100.0, 3.0, 5.0, -100.0, 7.0],
        },
        rules=["B2", "A1", "B2"],
    )
    s = summarize_files(tmp_path / "run")
    counts = dict.fromkeys(RULES, 0) | {"A1": 1, "B2": 2}
    assert s == {
        "samples": 3,
        "sim_time": 2.5,
        "distance": 4.0,
        "mean_speed": 2.0,
        "min_legs_in_contact": 0,
        "mean_legs_in_contact": 1.0,
        "rule_counts": counts,
    }
    assert list(s["rule_counts"]) == list(RULES)  # in the controller's order
    assert type(s["min_legs_in_contact"]) is int and type(s["samples"]) is int
    json.dumps(s)  # plain Python types


def test_summary_of_one_body_sample_has_no_speed(tmp_path):
    _write(
        tmp_path / "run",
        legs={"t": [0.0, 0.0], "contact": [True, True]},
        body={"t": [0.0, 0.0], "point": ["C", "C"], "x": [1.0, 2.0]},
        rules=[],
    )
    s = summarize_files(tmp_path / "run")
    assert s["distance"] == 0.0 and s["mean_speed"] is None and s["sim_time"] == 0.0
    assert s["min_legs_in_contact"] == 2 and s["mean_legs_in_contact"] == 2.0
    assert s["rule_counts"] == dict.fromkeys(RULES, 0)


def test_summary_of_empty_tables_is_undefined_not_an_error(tmp_path):
    _write(
        tmp_path / "run",
        legs={"t": pd.Series(dtype=float), "contact": pd.Series(dtype=bool)},
        body={
            "t": pd.Series(dtype=float),
            "point": pd.Series(dtype=str),
            "x": pd.Series(dtype=float),
        },
        rules=[],
    )
    s = summarize_files(tmp_path / "run")
    assert s == {
        "samples": 0,
        "sim_time": 0.0,
        "distance": None,
        "mean_speed": None,
        "min_legs_in_contact": None,
        "mean_legs_in_contact": None,
        "rule_counts": dict.fromkeys(RULES, 0),
    }


@pytest.mark.parametrize("rule", RULES)
def test_every_rule_is_counted_under_its_own_name(tmp_path, rule):
    _write(
        tmp_path / "run",
        legs={"t": [0.0], "contact": [False]},
        body={"t": [0.0], "point": ["C"], "x": [0.0]},
        rules=[rule, rule],
    )
    assert summarize_files(tmp_path / "run")["rule_counts"] == dict.fromkeys(RULES, 0) | {rule: 2}
