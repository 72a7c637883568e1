"""Intervals of the multirun report (`centipede.report.conditions`) and its figures on a
categorical × numeric study with a yes/no outcome, as the gap study is."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from centipede.report import write_report
from centipede.report.conditions import mean_interval, summarise, wilson
from report.html_check import read_report


def test_wilson_interval_matches_the_closed_form_values():
    # Wilson (1927) at z = 1.96: 3/3 → [0.4385, 1]; 0/10 → [0, 0.2775]; 5/10 → [0.2366, 0.7634].
    assert wilson(3, 3) == pytest.approx((0.43850, 1.0), abs=5e-5)
    assert wilson(0, 10) == pytest.approx((0.0, 0.27753), abs=5e-5)
    assert wilson(5, 10) == pytest.approx((0.23659, 0.76341), abs=5e-5)
    assert all(math.isnan(x) for x in wilson(0, 0))


def test_mean_interval_is_the_student_t_interval():
    # n = 3, s = 1: half-width t(0.975, 2)/√3 = 4.3027/1.7321 = 2.4841.
    mean, low, high = mean_interval(np.array([1.0, 2.0, 3.0, np.nan]))
    assert mean == 2.0 and (high - mean) == pytest.approx(2.48414, abs=1e-5)
    assert mean - low == pytest.approx(high - mean)
    assert math.isnan(mean_interval(np.array([4.0]))[1])


def test_summarise_treats_booleans_as_a_rate_and_skips_undefined():
    rate = summarise(pd.Series([True, True, False, None], dtype=object))
    assert rate["centre"] == pytest.approx(2 / 3) and rate["n"] == 3
    assert (rate["low"], rate["high"]) == pytest.approx(wilson(2, 3))
    number = summarise(pd.Series([1.0, None, 3.0], dtype=object))
    assert number["centre"] == 2.0 and number["n"] == 2


def gap_like_sweep(root: Path) -> Path:
    """controller (categorical) × terrain.width (numeric) × 3 seeds, summaries only;
    reflex crosses every width, baseline none."""
    sweep = root / "gap"
    (sweep).mkdir()
    (sweep / "multirun.yaml").write_text(
        "report_metrics: [crossing_success, speed]\nhydra:\n  overrides:\n    task: []\n"
        "  sweeper:\n    _target_: hydra._internal.core_plugins.basic_sweeper.BasicSweeper\n"
    )
    num = 0
    for controller in ("reflex", "baseline"):
        for width in (0.004, 0.008):
            for seed in range(3):
                overrides = [f"controller={controller}", f"terrain.width={width}", f"seed={seed}"]
                d = sweep / f"{num}_job"
                (d / ".hydra").mkdir(parents=True)
                (d / ".hydra" / "overrides.yaml").write_text("".join(f"- {o}\n" for o in overrides))
                (d / "summary.json").write_text(
                    json.dumps(
                        {
                            "status": "ok",
                            "reason": None,
                            "complete": True,
                            "crossing_success": controller == "reflex",
                            "speed": (0.045 if controller == "reflex" else 0.001) + 1e-3 * seed,
                        }
                    )
                )
                num += 1
    return sweep


def test_gap_like_report_plots_the_declared_outcomes_with_units(tmp_path):
    html = write_report(gap_like_sweep(tmp_path))
    parser = read_report(html)
    text = html.read_text()
    assert "conditions.png" in parser.links
    assert "3 jobs per condition" in text and "Wilson" in text
    headers = text[text.index('id="jobs"') :]
    assert "speed (m/s)" in headers and "terrain.width (m)" in headers
    # only the declared metrics in the compact table (not the 75 summary columns)
    keys = {c["data-key"] for c in parser.cells if "data-job" in c}
    assert keys == {"controller", "terrain.width", "seed", "status", "crossing_success", "speed"}


def test_an_optuna_sweep_gets_its_history_not_one_category_per_trial(tmp_path):
    sweep = tmp_path / "optuna"
    sweep.mkdir()
    (sweep / "multirun.yaml").write_text(
        "objective: speed\nhydra:\n  overrides:\n    task: []\n  sweeper:\n"
        "    _target_: hydra_plugins.hydra_optuna_sweeper.optuna_sweeper.OptunaSweeper\n"
        "    direction: maximize\n"
    )
    rng = np.random.default_rng(0)
    for num in range(6):
        v_stance, v_swing = (float(v) for v in rng.uniform(3.0, 8.0, size=2))  # 16 digits
        d = sweep / f"{num}_trial"
        (d / ".hydra").mkdir(parents=True)
        (d / ".hydra" / "overrides.yaml").write_text(
            f"- controller.v_stance={v_stance!r}\n- controller.v_swing={v_swing!r}\n"
        )
        (d / "summary.json").write_text(
            json.dumps({"status": "ok", "reason": None, "complete": True, "speed": 0.01 * v_stance})
        )
    html = write_report(sweep)
    parser = read_report(html)
    assert "optimisation.png" in parser.links and "conditions.png" not in parser.links
    assert "Optimisation of speed" in html.read_text()


def test_an_optuna_sweep_on_a_composite_objective_plots_it_from_the_summaries(tmp_path):
    """objective=animal_distance is no summary column: the report recomputes it from
    each trial's summary with the objective's own function and plots its history."""
    sweep = tmp_path / "optuna"
    sweep.mkdir()
    (sweep / "multirun.yaml").write_text(
        "objective: animal_distance\nhydra:\n  overrides:\n    task: []\n  sweeper:\n"
        "    _target_: hydra_plugins.hydra_optuna_sweeper.optuna_sweeper.OptunaSweeper\n"
        "    direction: minimize\n"
    )
    for num, w in enumerate((4.0, 3.0, 2.5)):
        d = sweep / f"{num}_trial"
        (d / ".hydra").mkdir(parents=True)
        (d / ".hydra" / "overrides.yaml").write_text(f"- controller.beta={1e-3 + num * 1e-4!r}\n")
        summary = {
            "status": "ok",
            "reason": None,
            "complete": True,
            "physically_valid": True,
            "wave_direction": "retrograde",
            "converged": True,
            "wave_number_lags": w,
            "speed_body_lengths_per_cycle": 0.41,
        }
        (d / "summary.json").write_text(json.dumps(summary))
    html = write_report(sweep)
    assert "optimisation.png" in read_report(html).links
    assert "Optimisation of animal_distance" in html.read_text()


def test_seed_statistics_rates_fisher_and_bootstrap(tmp_path):
    """The gap-like sweep: reflex crosses 3/3 at each width, baseline 0/3. Against the
    reference (controller=reflex at the first width) Fisher's p is 2 / C(6, 3) = 0.1
    for baseline and 1 for reflex at the other width; Wilson of 3/3 is [0.4385, 1]."""
    from centipede.report.conditions import seed_statistics
    from centipede.report.multirun import collect

    df = collect(gap_like_sweep(tmp_path))
    stats = seed_statistics(df, ["controller", "terrain.width"])
    assert stats.attrs["reference"] == "controller=reflex, terrain.width=0.004"
    success = stats[stats["metric"] == "crossing_success"].set_index("condition")
    assert success.loc["controller=reflex, terrain.width=0.004", "centre"] == 1.0
    assert success.loc["controller=reflex, terrain.width=0.004", "low"] == pytest.approx(
        0.43850, abs=5e-5
    )
    assert math.isnan(success.loc["controller=reflex, terrain.width=0.004", "fisher_p"])
    assert success.loc["controller=baseline, terrain.width=0.008", "fisher_p"] == pytest.approx(0.1)
    assert success.loc["controller=reflex, terrain.width=0.008", "fisher_p"] == pytest.approx(1.0)
    # metrics no job has (converged, …) are left out, not reported as empty
    assert set(stats["metric"]) == {"crossing_success"}


def test_multirun_report_has_the_convergence_and_validity_table(tmp_path):
    sweep = gap_like_sweep(tmp_path)
    for i, job in enumerate(sorted(sweep.glob("*_job"))):
        summary = json.loads((job / "summary.json").read_text())
        summary.update(converged=True, physically_valid=i % 2 == 0, convergence_time=0.1 * i)
        (job / "summary.json").write_text(json.dumps(summary))
    text = write_report(sweep).read_text()
    section = text[text.index('id="statistics"') : text.index('id="warnings"')]
    assert "Fisher" in section and "bootstrap" in section
    assert 'data-key="physically_valid"' in section
    assert 'data-key="convergence_time"' in section


def test_interval_of_a_never_negative_metric_is_drawn_from_zero(tmp_path):
    """Two jobs at 0.5 and 3.5 s: the 95 % t interval of their mean, 2 ± 19 s, reaches
    −17 s, a time no run can take; it is drawn from 0 (its upper end unchanged). A
    metric that does go negative keeps its whole interval."""
    import matplotlib

    matplotlib.use("Agg")
    from centipede.report import sweep_plots

    drawn = []
    original = matplotlib.axes.Axes.errorbar

    def spy(self, x, y, yerr=None, **kwargs):
        drawn.append((np.asarray(y, float), np.asarray(yerr, float)))
        return original(self, x, y, yerr=yerr, **kwargs)

    df = pd.DataFrame(
        {"status": ["ok", "ok"], "w": [1, 1], "time": [0.5, 3.5], "shift": [-0.5, 3.5]}
    )
    matplotlib.axes.Axes.errorbar = spy
    try:
        sweep_plots.plot_conditions(df, "w", [], ["time", "shift"], tmp_path / "c.png")
    finally:
        matplotlib.axes.Axes.errorbar = original
    (c_time, e_time), (c_shift, e_shift) = drawn
    half = 12.706 * 1.5  # t(0.975, 1 d.f.) × standard error (s / √2 = 1.5 s)
    assert c_time[0] == pytest.approx(2.0) and e_time[0, 0] == pytest.approx(2.0)
    assert e_time[1, 0] == pytest.approx(half, rel=1e-3)
    assert e_shift[0, 0] == pytest.approx(e_shift[1, 0]) == pytest.approx(12.706 * 2.0, rel=1e-3)
