"""The study tables of `experiments.gait_report` on synthetic grids with known answers:
means with their bootstrap interval, rates with Wilson's, and the tests against the
reference (Fisher for rates, Mann–Whitney for metrics, Spearman for a trend)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from analysis.test_animal import gait
from centipede.design import sample, write_design
from experiments.gait_report import (
    Study,
    animal_section,
    condition_table,
    markdown_table,
    scaling_lines,
    sobol_section,
    trend,
)

PARAMS = {"controller.v_stance": [1.0, 2.0], "robot.leg_stiffness": [5.0, 10.0]}
STUDY = Study("s", "robot.body_stiffness", 1.0e-3, ("speed",), ("crossing_success",), "t")


def _grid() -> pd.DataFrame:
    rows = []
    for level, speed, crossed in ((1.0e-3, 0.048, 10), (1.0e-2, 0.040, 2)):
        for seed in range(10):
            rows.append(
                {
                    "robot.body_stiffness": level,
                    "seed": seed,
                    "status": "ok",
                    "speed": speed + 1e-4 * seed,
                    "crossing_success": seed < crossed,
                }
            )
    return pd.DataFrame(rows)


def test_condition_table_gives_means_rates_intervals_and_tests():
    table = condition_table(_grid(), STUDY).set_index("level")
    ref, stiff = table.loc[1.0e-3], table.loc[1.0e-2]
    # speed in mm/s: 48 + 0.1·(0…9) → mean 48.45, inside its bootstrap interval
    assert ref["speed"] == pytest.approx(48.45)
    assert ref["speed_lo"] < 48.45 < ref["speed_hi"]
    assert stiff["speed"] == pytest.approx(40.45)
    # no overlap of the two samples of 10: Mann–Whitney's exact two-sided p = 2/C(20,10)
    assert stiff["speed_p"] == pytest.approx(2 / 184756)
    assert np.isnan(ref["speed_p"])  # the reference is not tested against itself
    # 10/10 against 2/10 crossed: Wilson intervals and Fisher's exact p
    assert (ref["crossing_success_k"], stiff["crossing_success_k"]) == (10, 2)
    assert ref["crossing_success_lo"] == pytest.approx(0.7225, abs=1e-4)
    assert stiff["crossing_success_p"] == pytest.approx(
        stats.fisher_exact([[2, 8], [10, 0]]).pvalue
    )
    text = markdown_table(condition_table(_grid(), STUDY), STUDY)
    assert "10/10" in text and "2/10" in text


def test_runs_that_did_not_end_ok_give_no_metric_but_count_in_rates():
    df = _grid()
    df.loc[0, ["status", "speed"]] = ["diverged", 99.0]
    table = condition_table(df, STUDY).set_index("level")
    # nine seeds left at the reference: 48 + 0.1·(1…9) mm/s
    assert table.loc[1.0e-3, "speed"] == pytest.approx(48.5)
    assert table.loc[1.0e-3, "crossing_success_n"] == 10


def test_trend_is_spearman_over_ok_runs():
    df = _grid()
    rho, p, n = trend(df, "robot.body_stiffness", "speed")
    assert n == 20 and rho < -0.8 and p < 1e-4


def test_scaling_lines_fit_the_power_laws_of_a_proportional_gait():
    """A gait that follows the contact point at a fixed spacing (d = 18 mm at every N)
    has W = L/d exactly: the fit gives α = 1 for W and 0 for d, intervals of zero width."""
    rows = []
    for n in (10, 15, 20, 30, 41):
        for seed in range(3):
            span = (n - 1) * 4e-3
            rows.append(
                {
                    "robot.n_legs": n,
                    "seed": seed,
                    "status": "ok",
                    "leg_span": span,
                    "wave_number_lags": span / 18e-3,
                    "foothold_spacing_mean": 18e-3,
                    "stride_length": 16e-3,
                }
            )
    fits = {
        line.split()[1]: [
            float(v)
            for v in line.split("α = ")[1]
            .split(" (")[0]
            .replace("[", "")
            .replace("]", "")
            .replace(",", "")
            .split()
        ]
        for line in scaling_lines(pd.DataFrame(rows))
        if line.startswith("- ")
    }
    assert fits["wave_number_lags"] == pytest.approx([1.0, 1.0, 1.0], abs=1e-9)
    assert fits["foothold_spacing_mean"] == pytest.approx([0.0, 0.0, 0.0], abs=1e-9)


def test_sobol_section_reports_the_indices_and_the_half_designs(tmp_path):
    """y = 3·V_stance (leg stiffness inert) over a 2⁶-sample design: S1 = ST = 1 for
    V_stance, 0 for the other, ST − S1 = 0, at N and at N/2; the figure is written."""
    sobol = {"method": "sobol", "seed": 3, "samples": 64, "parameters": PARAMS}
    sweep = tmp_path / "sensitivity_sobol"
    problem, x = sample(sobol)
    write_design(sweep, sobol, problem, x)
    summary = pd.DataFrame(
        {
            "job": np.arange(len(x)),
            "controller.v_stance": x[:, 0],
            "robot.leg_stiffness": x[:, 1],
            "status": "ok",
            "wave_number_lags": 3.0 * x[:, 0],
        }
    )
    summary.to_parquet(sweep / "summary.parquet")
    figures = tmp_path / "figures"
    figures.mkdir()
    text = sobol_section(tmp_path, figures)
    rows = {
        line.split(" | ")[1]: line.split(" | ")[2:]
        for line in text.splitlines()
        if line.startswith("| wave_number_lags |")
    }
    s1, st, interaction, half = rows["controller.v_stance"]
    assert s1.startswith("1.00 ±") and st.startswith("1.00 ±") and half == "1.00, 1.00 |"
    assert float(interaction) == 0.0
    assert rows["robot.leg_stiffness"][:2] == ["0.00 ± 0.00", "0.00 ± 0.00"]
    assert "S1, ST at N = 32" in text
    # every run ended ok: valid_fraction has no variance, left out and said so
    assert "left out: valid_fraction: 1 at every point" in text
    assert (figures / "gait_sobol.png").exists()


def _summary(job, w, blc, **over):
    """A trial's summary row: test_animal's admissible gait, its job and a parameter."""
    row = {"job": job, "foothold_spacing_mean": 0.018, "order_parameter_mean": 0.9}
    return {**gait(w, blc, **over), **row, "controller.beta": 1.5e-3}


def test_animal_section_ranks_trials_by_the_objective_admissible_first(tmp_path):
    """An invalid trial exactly at the target ranks after every admissible one; the
    closest admissible trial (W 3, BLC 0.41: D = 0.5) heads the table."""
    trials = pd.DataFrame(
        [
            _summary(0, 4.0, 0.2),
            _summary(1, 2.0, 0.41, physically_valid=False),
            _summary(2, 3.0, 0.41),
        ]
    )
    (tmp_path / "animal_search").mkdir()
    trials.to_parquet(tmp_path / "animal_search" / "summary.parquet")
    figures = tmp_path / "figures"
    figures.mkdir()
    text = animal_section(tmp_path, figures)
    table = [line for line in text.splitlines() if line.startswith("| ") and "trial" not in line]
    assert [line.split(" | ")[0] for line in table] == ["| 2", "| 0", "| 1"]
    assert "3 trials, 2 admissible" in text
    assert table[0].split(" | ")[1] == "0.5"
    assert (figures / "gait_animal_search.png").exists()
