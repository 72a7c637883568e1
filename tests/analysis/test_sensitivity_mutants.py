"""The sensitivity indices are SALib's, called with the documented settings, on a
metric whose indices depend on every one of them (mutation campaign, docs/testing.md).

y = a·b + a² over a ∈ [1, 2], b ∈ [5, 10] is non-linear and has an interaction, so
Morris' μ, μ*, σ and their bootstrap interval, and Sobol' S1/ST and their intervals,
all depend on the levels, the seed, the resamples and the confidence level: the
module's numbers must equal SALib's own with exactly those (1e-12: the same
computation). Known-answer checks of the estimators themselves are in test_design.py.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from SALib.analyze import morris, sobol

from centipede.analysis.sensitivity import (
    VALID,
    Design,
    morris_indices,
    point_means,
    sensitivity,
    sobol_indices,
)
from centipede.design import sample, write_design

PARAMS = {"controller.v_stance": [1.0, 2.0], "robot.leg_stiffness": [5.0, 10.0]}
MORRIS = {"method": "morris", "seed": 3, "trajectories": 6, "levels": 4, "parameters": PARAMS}
SOBOL = {"method": "sobol", "seed": 3, "samples": 16, "parameters": PARAMS}


def _y(x: np.ndarray) -> np.ndarray:
    return x[:, 0] * x[:, 1] + x[:, 0] ** 2


def _design(settings: dict) -> tuple[Design, pd.DataFrame]:
    """The design (its settings as given: SALib sampled with MORRIS/SOBOL's) and the
    point means of y and z = 2y."""
    problem, x = sample({**(MORRIS if settings["method"] == "morris" else SOBOL)})
    points = pd.DataFrame(x, columns=problem["names"])
    points.insert(0, "point", np.arange(len(x)))
    means = pd.DataFrame({"point": points["point"], "y": _y(x), "z": 2 * _y(x)})
    return Design(settings=settings, problem=problem, points=points), means


def _salib_morris(design: Design, y: np.ndarray, seed: int, levels: int) -> dict:
    x = design.points[design.names].to_numpy()
    return morris.analyze(
        design.problem,
        x,
        y,
        num_levels=levels,
        conf_level=0.95,
        num_resamples=1000,
        print_to_console=False,
        seed=seed,
    )


@pytest.mark.parametrize(
    "settings, seed, levels",
    [
        ({"method": "morris", "seed": 5, "levels": 4}, 5, 4),
        ({"method": "morris"}, 0, 4),  # SALib's sampler's defaults
    ],
)
def test_morris_indices_are_salib_s_with_the_design_s_settings(settings, seed, levels, capsys):
    design, means = _design(settings)
    ix = morris_indices(design, means, ["y", "z"])
    assert capsys.readouterr().out == ""  # nothing printed
    assert list(ix.columns) == [
        "metric",
        "parameter",
        "mu_star",
        "mu_star_conf",
        "mu",
        "sigma",
        "trajectories",
        "trajectories_dropped",
    ]
    assert ix["metric"].tolist() == ["y", "y", "z", "z"]
    assert ix["parameter"].tolist() == design.names * 2
    for metric, scale in (("y", 1.0), ("z", 2.0)):
        expected = _salib_morris(
            design, scale * _y(design.points[design.names].to_numpy()), seed, levels
        )
        rows = ix[ix["metric"] == metric]
        for key in ("mu_star", "mu_star_conf", "mu", "sigma"):
            np.testing.assert_allclose(rows[key], expected[key], rtol=1e-12, err_msg=key)
    assert (ix["trajectories"] == 6).all() and (ix["trajectories_dropped"] == 0).all()
    assert ix["mu_star_conf"].gt(0).all() and ix["sigma"].gt(0).all()  # a real interval


def test_morris_needs_two_complete_trajectories():
    design, means = _design(MORRIS)
    k = len(design.names) + 1  # points per trajectory
    two = means.copy()
    two.loc[2 * k :, "y"] = np.nan  # trajectories 3–6 incomplete: 2 remain
    ix = morris_indices(design, two, ["y"])
    assert (ix["trajectories"] == 2).all() and (ix["trajectories_dropped"] == 4).all()
    one = means.copy()
    one.loc[k:, "y"] = np.nan
    with pytest.raises(ValueError, match=r"^y: fewer than 2 complete trajectories \(1\)$"):
        morris_indices(design, one, ["y"])


@pytest.mark.parametrize(
    "settings, seed", [(dict(SOBOL, seed=5), 5), ({"method": "sobol", "samples": 16}, 0)]
)
def test_sobol_indices_are_salib_s_with_the_design_s_seed(settings, seed, capsys):
    design, means = _design(settings)
    ix = sobol_indices(design, means, ["y", "z"])
    assert capsys.readouterr().out == ""
    assert list(ix.columns) == [
        "metric",
        "parameter",
        "S1",
        "S1_conf",
        "ST",
        "ST_conf",
        "base_samples",
    ]
    assert (ix["base_samples"] == 16).all()
    assert ix["metric"].tolist() == ["y", "y", "z", "z"]
    for metric, scale in (("y", 1.0), ("z", 2.0)):
        expected = sobol.analyze(
            design.problem,
            scale * _y(design.points[design.names].to_numpy()),
            calc_second_order=False,
            conf_level=0.95,
            num_resamples=1000,
            print_to_console=False,
            seed=seed + 1,  # SALib seeds only a truthy seed: the module adds 1
        )
        rows = ix[ix["metric"] == metric]
        for key in ("S1", "S1_conf", "ST", "ST_conf"):
            np.testing.assert_allclose(rows[key], expected[key], rtol=1e-12, err_msg=key)


def test_sobol_intervals_of_the_default_seed_are_reproducible():
    """Design seed 0 (the default): SALib's Sobol' analysis reads an int seed 0 as "no
    seed" and draws its bootstrap from the global state; the module passes seed + 1,
    so two analyses of one design give the same intervals, bit for bit."""
    design, means = _design({"method": "sobol", "seed": 0, "samples": 16})
    first = sobol_indices(design, means, ["y"])
    np.random.seed(1)  # the global state must not matter
    pd.testing.assert_frame_equal(sobol_indices(design, means, ["y"]), first)


def test_sobol_refuses_holes_naming_the_metric_and_their_number():
    design, means = _design(SOBOL)
    means.loc[[1, 4], "z"] = np.nan
    n = len(means)
    with pytest.raises(ValueError, match=rf"^z: 2 of {n} points have no value; Sobol'"):
        sobol_indices(design, means, ["z"])


def _sweep(tmp_path, settings: dict, metrics: dict) -> None:
    """A design sweep folder: its design files and summary.parquet, one job per point."""
    problem, x = sample(settings)
    write_design(tmp_path, settings, problem, x)
    table = pd.DataFrame(x, columns=problem["names"])
    table.insert(0, "job", np.arange(len(x)))
    table["status"] = "ok"
    for name, values in metrics.items():
        table[name] = values(x)
    table.to_parquet(tmp_path / "summary.parquet", index=False)


def test_sensitivity_of_a_sweep_folder(tmp_path):
    """The chosen metrics that the summary has (and the valid fraction), the indices
    of each, and the metrics without indices with the reason."""
    _sweep(
        tmp_path,
        MORRIS,
        {
            "speed": _y,
            # only the first trajectory (points 0–2) has a value
            "step_period": lambda x: np.where(np.arange(len(x)) < 3, 1.0, np.nan),
        },
    )
    design, means, ix, skipped = sensitivity(tmp_path, ["speed", "step_period", "absent", VALID])
    assert design.method == "morris" and design.names == list(PARAMS)
    assert list(means.columns) == ["point", "jobs", "speed", "step_period", VALID]
    assert sorted(set(ix["metric"])) == ["speed", VALID]
    speed = ix[ix["metric"] == "speed"]
    expected = _salib_morris(design, _y(design.points[design.names].to_numpy()), 3, 4)
    np.testing.assert_allclose(speed["mu_star"], expected["mu_star"], rtol=1e-12)
    assert skipped == {"step_period": "step_period: fewer than 2 complete trajectories (1)"}


def test_sensitivity_uses_the_method_of_the_design(tmp_path):
    _sweep(tmp_path, SOBOL, {"speed": _y})
    _, _, ix, skipped = sensitivity(tmp_path)  # the default metrics the summary has
    assert sorted(set(ix["metric"])) == ["speed"]
    # every job ended ok: the valid fraction has no variance to apportion
    assert skipped == {VALID: f"{VALID}: 1 at every point, no variance to apportion"}
    assert "S1" in ix.columns


def test_sensitivity_refuses_a_sweep_without_any_usable_metric(tmp_path):
    _sweep(tmp_path, MORRIS, {"speed": lambda x: np.full(len(x), np.nan)})
    with pytest.raises(ValueError, match=r"^none of the metrics \['absent'\] is in the summary$"):
        sensitivity(tmp_path, ["absent"])
    with pytest.raises(
        ValueError,
        match=r"^no metric has indices: speed: fewer than 2 complete trajectories \(0\)$",
    ):
        sensitivity(tmp_path, ["speed"])


def test_point_means_of_one_job_per_point_are_the_values(tmp_path):
    _sweep(tmp_path, MORRIS, {"speed": _y})
    design, means, _, _ = sensitivity(tmp_path, ["speed"])
    np.testing.assert_allclose(means["speed"], _y(design.points[design.names].to_numpy()))
    assert (means["jobs"] == 1).all()
    summary = pd.read_parquet(tmp_path / "summary.parquet")
    assert point_means(design, summary, ["speed"])["speed"].equals(means["speed"])


def _summary(design: Design, seeds: int = 2) -> pd.DataFrame:
    """``seeds`` ok jobs per point (points outermost), each with its point's values and
    the metric y of its point."""
    x = design.points[design.names].to_numpy()
    rows = np.repeat(np.arange(len(x)), seeds)
    table = pd.DataFrame(x[rows], columns=design.names)
    table.insert(0, "job", np.arange(len(rows)))
    table["status"] = "ok"
    table["y"] = _y(x)[rows]
    return table


def test_point_means_refuse_a_summary_that_is_not_the_design_s():
    design, _ = _design(MORRIS)
    summary = _summary(design)
    with pytest.raises(
        ValueError,
        match=r"^summary.parquet has no column for design parameters \['robot.leg_stiffness'\]$",
    ):
        point_means(design, summary.drop(columns="robot.leg_stiffness"), ["y"])
    n = len(summary)
    with pytest.raises(ValueError, match=rf"^{n - 1} jobs for 18 design points: not a whole"):
        point_means(design, summary.iloc[:-1], ["y"])
    for rel in (1e-9, 1e-6):  # a recorded value off by a relative 1e-9 is another point
        wrong = summary.copy()
        wrong.loc[13, "controller.v_stance"] *= 1 + rel
        wrong.loc[0, design.names] = np.nan  # a job without values (missing) is not judged
        with pytest.raises(
            ValueError, match=r"^job 13's parameters are not those of design point 6$"
        ):
            point_means(design, wrong, ["y"])


def test_point_means_of_failed_missing_and_non_numeric_jobs():
    design, _ = _design(MORRIS)
    summary = _summary(design)
    last = len(design.points) - 1
    summary.loc[summary["job"] >= 2 * last, "status"] = "error"  # the last point failed
    summary.loc[summary["job"] < 2, "status"] = ["missing", "running"]  # point 0: not run
    summary["y"] = summary["y"].astype(object)
    summary.loc[2, "y"] = "n/a"  # point 1, an ok job without a number
    means = point_means(design, summary, ["y", VALID])
    assert means["jobs"].tolist() == [0] + [2] * (last - 1) + [0]
    assert np.isnan(means.loc[0, VALID]) and means.loc[last, VALID] == 0.0
    assert (means.loc[1 : last - 1, VALID] == 1.0).all()
    x = design.points[design.names].to_numpy()
    assert means.loc[1, "y"] == _y(x)[1]  # the other job of point 1
    assert np.isnan(means.loc[0, "y"]) and np.isnan(means.loc[last, "y"])
    np.testing.assert_allclose(means.loc[2 : last - 1, "y"], _y(x)[2:last], rtol=1e-12)


def test_morris_reads_the_levels_of_the_design():
    settings = dict(MORRIS, levels=6)
    problem, x = sample(settings)
    points = pd.DataFrame(x, columns=problem["names"])
    points.insert(0, "point", np.arange(len(x)))
    design = Design(settings=settings, problem=problem, points=points)
    means = pd.DataFrame({"point": points["point"], "y": _y(x)})
    ix = morris_indices(design, means, ["y"])
    expected = _salib_morris(design, _y(x), 3, 6)
    np.testing.assert_allclose(ix["mu_star_conf"], expected["mu_star_conf"], rtol=1e-12)
    np.testing.assert_allclose(ix["mu"], expected["mu"], rtol=1e-12)


def test_sensitivity_table_is_one_table_and_every_reason_is_listed(tmp_path):
    nan = lambda x: np.full(len(x), np.nan)  # noqa: E731
    _sweep(tmp_path, MORRIS, {"speed": _y, "duty_factor": _y, "a": nan, "b": nan})
    _, _, ix, _ = sensitivity(tmp_path, ["speed", "duty_factor"])
    assert ix.index.equals(pd.RangeIndex(4))  # rows numbered 0 … 3, not 0, 1, 0, 1
    with pytest.raises(ValueError) as refused:
        sensitivity(tmp_path, ["a", "b"])
    assert str(refused.value) == (
        "no metric has indices: a: fewer than 2 complete trajectories (0); "
        "b: fewer than 2 complete trajectories (0)"
    )
