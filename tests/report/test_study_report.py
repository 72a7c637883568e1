"""The terrain study's tables: rates with Wilson intervals and Fisher tests against the
full law, means with bootstrap intervals (experiments/study_report.py), and the
before/on/after tables from run directories (experiments/obstacle_report.py).

The known answers: Wilson's interval of 10/10 is [0.72, 1] and of 2/10 [0.057, 0.51]
(Wilson 1927, z = 1.96); Fisher's two-sided p of 10/10 against 2/10 is 0.00072 (the
hypergeometric tables as or less likely than it: 2·C(10,10)C(10,2)/C(20,12) = 90/125970).
"""

import math

import numpy as np
import pandas as pd
import pytest
from analysis.synthetic_gait import wave_gait, write_run

from experiments.obstacle_report import CONDITIONS, condition_tables, run_dirs
from experiments.study_report import CROSSING_METRICS, CROSSING_RATES, condition_rows


def _grid() -> pd.DataFrame:
    """Ten seeds of reflex and no_contact_rules at one gap width: reflex crosses on
    every seed at 48 mm/s, the ablation on seeds 0 and 1 only, at 40 mm/s."""
    rows = []
    for controller, crossed in (("reflex", range(10)), ("no_contact_rules", range(2))):
        for seed in range(10):
            ok = seed in crossed
            rows.append(
                {
                    "controller": controller,
                    "gap_mm": 8.0,
                    "seed": seed,
                    "status": "ok",
                    "diverged": False,
                    "crossing_success": ok,
                    "crossed": ok,
                    "body_touched_ground": None if controller == "reflex" else not ok,
                    "time_to_cross": 1.9 if ok else None,
                    "speed": 0.048 if controller == "reflex" else 0.040,
                    "support_legs_min_crossing": 3 + seed % 2,
                }
            )
    return pd.DataFrame(rows)


def test_rates_carry_wilson_intervals_and_fisher_tests_against_reflex():
    table = condition_rows(_grid(), "gap_mm", CROSSING_RATES, CROSSING_METRICS)
    full = table[table["controller"] == "reflex"].iloc[0]
    ablation = table[table["controller"] == "no_contact_rules"].iloc[0]
    assert (full["crossing_success_k"], full["crossing_success_n"]) == (10, 10)
    assert (full["crossing_success_lo"], full["crossing_success_hi"]) == pytest.approx(
        (0.7225, 1.0), abs=1e-4
    )
    assert math.isnan(full["crossing_success_p"])  # reflex is the reference
    assert (ablation["crossing_success_lo"], ablation["crossing_success_hi"]) == pytest.approx(
        (0.0567, 0.5098), abs=1e-4
    )
    assert ablation["crossing_success_p"] == pytest.approx(90 / 125970)
    # a null (not judged) counts as not happened: reflex never touched the ground
    assert full["body_touched_ground_k"] == 0
    assert ablation["body_touched_ground_k"] == 8


def test_means_carry_bootstrap_intervals_and_the_fewest_support_legs():
    """Equal values over seeds: the mean and its interval are the value (48 mm/s); the
    time to cross is over the two crossing runs only; the fewest support legs is the
    minimum over seeds (3)."""
    table = condition_rows(_grid(), "gap_mm", CROSSING_RATES, CROSSING_METRICS)
    full = table[table["controller"] == "reflex"].iloc[0]
    ablation = table[table["controller"] == "no_contact_rules"].iloc[0]
    assert (full["speed"], full["speed_lo"], full["speed_hi"]) == pytest.approx((48.0,) * 3)
    assert ablation["time_to_cross"] == pytest.approx(1.9)
    assert full["support_legs_min_crossing"] == 3


def _layout(x_start, x_end):
    return [
        {"name": "ground_1", "x_start": -0.2, "x_end": x_start, "top": 0.0},
        {"name": "block_1", "x_start": x_start, "x_end": x_end, "top": 1e-3},
        {"name": "ground_2", "x_start": x_end, "x_end": 2.0, "top": 0.0},
    ]


def test_obstacle_tables_pair_each_obstacle_run_with_the_flat_run_of_its_seed(tmp_path):
    """Three seeds whose "obstacle" runs are the flat synthetic wave under a layout with
    a block (nothing in the gait changes): every paired difference is 0, every p 1;
    only the conditions with runs appear; a flat grid with two runs of one seed is
    refused (the pairing would be ambiguous)."""
    gait = wave_gait(n_ticks=1001)
    condition = next(c for c in CONDITIONS if c.grid == "steps_windows")
    rows = {"steps_windows": [], "reproduce_flat": []}
    for seed in range(3):
        for grid, layout in (
            ("steps_windows", _layout(0.2505, 0.2605)),
            ("reproduce_flat", gait.manifest["terrain_layout"]),
        ):
            fields = {f: getattr(gait, f) for f in gait.__dataclass_fields__}
            fields["manifest"] = {**gait.manifest, "terrain_layout": layout, "seed": seed}
            job = f"{seed}_seed={seed}"
            write_run(type(gait)(**fields), tmp_path / grid / job)
            rows[grid].append({"seed": seed, "status": "ok", "job_dir": job})
    for grid, r in rows.items():
        pd.DataFrame(r).to_parquet(tmp_path / grid / "summary.parquet")
    per_seed, tests = condition_tables(tmp_path, "reproduce_flat")
    assert set(tests["condition"]) == {condition.label}
    assert sorted(per_seed["seed"].unique()) == [0, 1, 2]
    defined = tests[tests["seeds"] > 0]
    assert not defined.empty
    assert np.allclose(defined["difference"], 0.0, atol=1e-12)
    assert (defined["p"] == 1.0).all() and (defined["p_holm"] == 1.0).all()
    pd.DataFrame(rows["reproduce_flat"] * 2).to_parquet(tmp_path / "dup.parquet")
    (tmp_path / "dup").mkdir()
    (tmp_path / "dup.parquet").rename(tmp_path / "dup" / "summary.parquet")
    with pytest.raises(ValueError, match="several runs"):
        run_dirs(tmp_path, "dup", None, None)
