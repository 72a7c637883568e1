"""Sensitivity designs (issue 12, item 3): the sampling, the jobs of a design sweep, the
indices on synthetic metrics with known answers, and one small design through the CLI.

Known answers: for a metric y = 3·a (a ∈ [1, 2]) that does not depend on b, every
elementary effect of a is 3·(2 − 1) = 3 (SALib scales each parameter to its range), so
Morris gives μ*_a = μ_a = 3 and σ_a = 0, and μ*_b = 0; Sobol' gives S1_a = ST_a = 1 and
S1_b = ST_b = 0 up to the estimator's error on 2⁸ base samples (its own 95 % interval).
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from conftest import run_cli
from hydra.core.override_parser.overrides_parser import OverridesParser

from centipede.analysis.sensitivity import (
    DEFAULT_METRICS,
    VALID,
    load_design,
    morris_indices,
    point_means,
    sobol_indices,
)
from centipede.design import design_jobs, problem_of, sample, write_design
from centipede.report.multirun import collect

PARAMS = {"controller.v_stance": [1.0, 2.0], "robot.leg_stiffness": [5.0, 10.0]}
MORRIS = {"method": "morris", "seed": 3, "trajectories": 6, "levels": 4, "parameters": PARAMS}
SOBOL = {"method": "sobol", "seed": 3, "samples": 256, "parameters": PARAMS}
PARSER = OverridesParser.create()


def test_morris_points_are_trajectories_on_the_grid_within_bounds():
    problem, x = sample(MORRIS)
    assert problem["names"] == list(PARAMS)
    assert x.shape == (6 * 3, 2)
    for (lo, hi), col in zip(problem["bounds"], x.T):
        levels = (col - lo) / (hi - lo) * 3  # 4 levels: 0, 1/3, 2/3, 1 of the range
        assert np.allclose(levels, np.round(levels)) and col.min() >= lo and col.max() <= hi
    # along a trajectory, consecutive points differ in exactly one parameter
    for t in x.reshape(6, 3, 2):
        assert ((np.diff(t, axis=0) != 0).sum(axis=1) == 1).all()
    # the draw is the design's: same seed, same bits; another seed, other points
    assert np.array_equal(sample(MORRIS)[1], x)
    assert not np.array_equal(sample({**MORRIS, "seed": 4})[1], x)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"parameters": {}}, "is empty"),
        ({"parameters": {"controller.beta": [2e-3, 1e-3]}}, "low must be below high"),
        ({"parameters": {"controller.beta": [1e-3, float("nan")]}}, "expected [low, high]"),
        ({"parameters": {"controller.beta": [1e-3]}}, "expected [low, high]"),
        ({"method": "fast"}, "one of ('morris', 'sobol')"),
        ({"levels": 3}, "even number of levels"),
        ({"trajectories": 1}, "≥ 2 trajectories"),
    ],
)
def test_designs_that_cannot_be_meant_are_refused(change, message):
    with pytest.raises(ValueError) as err:
        sample({**MORRIS, **change})
    assert message in str(err.value)


def test_sobol_needs_a_power_of_two():
    with pytest.raises(ValueError, match="power of two"):
        sample({**SOBOL, "samples": 100})
    problem, x = sample(SOBOL)
    assert x.shape == (256 * (2 + 2), 2)  # first order and total: N·(k + 2)
    assert problem_of(PARAMS)["num_vars"] == 2


def test_jobs_cross_points_with_the_command_line_seeds_outermost_points():
    _, x = sample(MORRIS)
    jobs = design_jobs(MORRIS, ["seed=0,1", "robot.n_legs=8"], PARSER)
    assert len(jobs) == 2 * len(x)
    # a point's two seeds are neighbours, its values exact (repr round-trips)
    assert jobs[0][:2] == jobs[1][:2]
    assert [j[2:] for j in jobs[:2]] == [["seed=0", "robot.n_legs=8"], ["seed=1", "robot.n_legs=8"]]
    assert float(jobs[2][0].split("=")[1]) == x[1, 0]
    with pytest.raises(ValueError, match="is a parameter of the design"):
        design_jobs(MORRIS, ["controller.v_stance=3"], PARSER)
    with pytest.raises(ValueError, match="only discrete sweeps"):
        design_jobs(MORRIS, ["seed=range(0,3)", "controller.beta=interval(0,1)"], PARSER)


def _synthetic_sweep(tmp_path, design, metric, seeds=(0, 1), status=None):
    """A sweep directory with the design's files and a summary table whose metric is
    ``metric(a, b)`` plus a seed offset that averages out (+δ, −δ)."""
    problem, x = sample(design)
    write_design(tmp_path, design, problem, x)
    rows = []
    for k, (a, b) in enumerate(x):
        for s in seeds:
            rows.append(
                {
                    "job": len(rows),
                    "seed": s,
                    "controller.v_stance": a,
                    "robot.leg_stiffness": b,
                    "status": (status or {}).get(k, "ok"),
                    "y": metric(a, b) + (0.01 if s == 0 else -0.01),
                }
            )
    return load_design(tmp_path), pd.DataFrame(rows)


def test_morris_indices_of_a_known_linear_metric(tmp_path):
    design, summary = _synthetic_sweep(tmp_path, MORRIS, lambda a, b: 3.0 * a)
    means = point_means(design, summary, ["y"])
    assert (means["jobs"] == 2).all()
    assert np.allclose(means["y"], 3.0 * design.points["controller.v_stance"], atol=1e-12)
    ix = morris_indices(design, means, ["y"]).set_index("parameter")
    a, b = ix.loc["controller.v_stance"], ix.loc["robot.leg_stiffness"]
    assert a["mu_star"] == pytest.approx(3.0) and a["mu"] == pytest.approx(3.0)
    assert a["sigma"] == pytest.approx(0.0, abs=1e-9)
    assert b["mu_star"] == pytest.approx(0.0, abs=1e-9)
    assert (ix["trajectories"] == 6).all() and (ix["trajectories_dropped"] == 0).all()


def test_morris_drops_the_trajectory_of_a_failed_point(tmp_path):
    # point 4 lies on trajectory 1 (points 3–5); its jobs failed
    design, summary = _synthetic_sweep(tmp_path, MORRIS, lambda a, b: 3.0 * a, status={4: "error"})
    means = point_means(design, summary, ["y"])
    assert means.loc[4, "jobs"] == 0 and np.isnan(means.loc[4, "y"])
    ix = morris_indices(design, means, ["y"])
    assert (ix["trajectories"] == 5).all() and (ix["trajectories_dropped"] == 1).all()
    assert ix.set_index("parameter").loc["controller.v_stance", "mu_star"] == pytest.approx(3.0)


def test_a_diverged_run_gives_no_metric_and_lowers_the_valid_fraction(tmp_path):
    """A diverged run stopped early: its metrics describe a second or two, not the gait,
    so they do not count; the share of a point's jobs that ended ok is its own metric."""
    design, summary = _synthetic_sweep(tmp_path, MORRIS, lambda a, b: 3.0 * a)
    summary.loc[(summary["job"] == 8), "status"] = "diverged"  # point 4, seed 0
    summary.loc[(summary["job"] == 8), "y"] = 1e3
    means = point_means(design, summary, ["y", VALID])
    assert means.loc[4, "jobs"] == 1 and means.loc[4, VALID] == 0.5
    assert means.loc[4, "y"] == pytest.approx(
        3.0 * design.points.loc[4, "controller.v_stance"] - 0.01
    )
    assert (means.drop(index=4)[VALID] == 1.0).all()
    summary.loc[(summary["job"] == 9), "status"] = "missing"  # not run yet: not counted
    assert point_means(design, summary, [VALID]).loc[4, VALID] == 0.0


def test_sobol_indices_of_a_known_metric_and_refusal_of_holes(tmp_path):
    design, summary = _synthetic_sweep(tmp_path, SOBOL, lambda a, b: 3.0 * a, seeds=(0,))
    means = point_means(design, summary, ["y"])
    ix = sobol_indices(design, means, ["y"]).set_index("parameter")
    a, b = ix.loc["controller.v_stance"], ix.loc["robot.leg_stiffness"]
    # y − 0.01 is exactly linear in a: the estimators are exact up to rounding for S1_a,
    # ST_a; b's indices are zero
    assert a["S1"] == pytest.approx(1.0, abs=a["S1_conf"] + 1e-9)
    assert a["ST"] == pytest.approx(1.0, abs=a["ST_conf"] + 1e-9)
    assert abs(b["S1"]) <= 1e-9 and abs(b["ST"]) <= 1e-9
    means.loc[7, "y"] = np.nan
    with pytest.raises(ValueError, match="1 of 1024 points have no value"):
        sobol_indices(design, means, ["y"])
    means["y"] = 1.0  # e.g. valid_fraction when every run ended ok
    with pytest.raises(ValueError, match="1 at every point, no variance to apportion"):
        sobol_indices(design, means, ["y"])


def test_sobol_intervals_are_the_same_on_every_call_even_for_design_seed_0(tmp_path):
    """SALib seeds the Sobol' bootstrap only for a truthy seed: design seed 0 (the
    experiments') must still give bit-identical intervals call after call."""
    design, summary = _synthetic_sweep(
        tmp_path, {**SOBOL, "seed": 0, "samples": 64}, lambda a, b: a * b, seeds=(0,)
    )
    means = point_means(design, summary, ["y"])
    np.random.seed(1)  # the global state SALib would otherwise draw from
    first = sobol_indices(design, means, ["y"])
    np.random.seed(2)
    assert first.equals(sobol_indices(design, means, ["y"]))


def test_the_sobol_design_is_nested_and_its_prefix_gives_the_smaller_designs_indices(
    tmp_path,
):
    """The first n·(k + 2) points of the N-sample design are the n-sample design, bit
    for bit (scrambled Sobol' sequence, same seed), so ``base_samples=n`` on the N-run
    is the n-design's analysis: how the indices move from N/2 to N says whether N was
    enough (docs/gait.md §2)."""
    _, x256 = sample(SOBOL)
    _, x64 = sample({**SOBOL, "samples": 64})
    assert np.array_equal(x256[: 64 * 4], x64)

    def curve(a: float, b: float) -> float:  # with an interaction, so ST ≠ S1
        return 3.0 * a + 0.2 * a * b

    design, summary = _synthetic_sweep(tmp_path / "n256", SOBOL, curve, seeds=(0,))
    small, small_summary = _synthetic_sweep(
        tmp_path / "n64", {**SOBOL, "samples": 64}, curve, seeds=(0,)
    )
    full = point_means(design, summary, ["y"])
    prefix = sobol_indices(design, full, ["y"], base_samples=64)
    alone = sobol_indices(small, point_means(small, small_summary, ["y"]), ["y"])
    cols = ["S1", "S1_conf", "ST", "ST_conf"]
    assert np.array_equal(prefix[cols].to_numpy(), alone[cols].to_numpy())
    assert (prefix["base_samples"] == 64).all()
    assert (sobol_indices(design, full, ["y"])["base_samples"] == 256).all()
    for bad in (3, 512, 1):
        with pytest.raises(ValueError, match="a power of two in"):
            sobol_indices(design, full, ["y"], base_samples=bad)


def test_the_sobol_page_shows_s1_st_their_intervals_and_the_interactions(tmp_path):
    """y = a·b over the ranges has an interaction: ST > S1 for both parameters; the page
    and its CSV carry S1, ST, their 95 % half-widths and ST − S1."""
    from centipede.report.sensitivity import write_sensitivity_report

    design, summary = _synthetic_sweep(tmp_path, {**SOBOL, "samples": 64}, lambda a, b: a * b)
    summary.rename(columns={"y": "wave_number_lags"}).to_parquet(tmp_path / "summary.parquet")
    page = write_sensitivity_report(tmp_path, ["wave_number_lags"]).read_text()
    for column in ("S1", "S1_conf", "ST", "ST_conf", "ST − S1"):
        assert f"<th>{column}</th>" in page
    assert "Sobol indices (SALib) of 2 parameters" in page
    ix = pd.read_csv(tmp_path / "sensitivity" / "indices.csv")
    assert (ix["ST"] > ix["S1"]).all() and (ix["S1_conf"] > 0).all()


def test_a_design_runs_through_the_cli_and_resumes(tmp_path):
    sweep = tmp_path / "design"
    args = (
        "-m",
        "hydra/sweeper=design",
        "++hydra.sweeper.design.parameters={controller.v_stance:[4.0,6.0],controller.beta:[1.2e-3,1.8e-3]}",
        "hydra.sweeper.design.trajectories=2",
        "engine=mujoco",
        "robot.n_legs=8",
        "sim.duration=1.5",
        f"hydra.sweep.dir={sweep}",
    )
    res = run_cli(*args)
    assert res.returncode == 0, res.stderr[-3000:]
    meta = json.loads((sweep / "design.json").read_text())
    assert meta["points"] == 6 and meta["problem"]["names"] == [
        "controller.v_stance",
        "controller.beta",
    ]
    points = pd.read_parquet(sweep / "design.parquet")
    table = pd.read_parquet(sweep / "summary.parquet").sort_values("job")
    assert len(table) == 6 and (table["status"] == "ok").all()
    # each job ran its point, every bit of it
    assert np.array_equal(table["controller.v_stance"].to_numpy(), points["controller.v_stance"])
    manifest = json.loads((sweep / table["job_dir"].iloc[3] / "manifest.json").read_text())
    assert manifest["config"]["controller"]["beta"] == points["controller.beta"].iloc[3]
    page = (sweep / "sensitivity" / "index.html").read_text()
    assert "Morris screening (SALib) of 2 parameters" in page
    indices = pd.read_csv(sweep / "sensitivity" / "indices.csv")
    assert set(indices["parameter"]) == {"controller.v_stance", "controller.beta"}
    assert indices["mu_star"].notna().all()
    # 1.5 s give a speed everywhere; a metric without complete trajectories is listed
    # as left out, with the reason, not silently dropped
    assert "speed" in set(indices["metric"])
    for m in set(DEFAULT_METRICS) - set(indices["metric"]):
        assert f"{m}: fewer than 2 complete trajectories" in page
    # a job that never ran is expected (missing), with its point's overrides
    (gone,) = [d for d in sweep.iterdir() if d.name.startswith("5_")]
    import shutil

    shutil.rmtree(gone)
    df = collect(sweep).set_index("job")
    assert df.loc[5, "status"] == "missing"
    assert df.loc[5, "controller.v_stance"] == points["controller.v_stance"].iloc[5]
    # resume runs only that one
    res = run_cli(*args, "resume=true")
    assert res.returncode == 0, res.stderr[-3000:]
    assert (
        res.stderr.count("is finished (status ok), skipped")
        + res.stdout.count("is finished (status ok), skipped")
        == 5
    )
    assert (pd.read_parquet(sweep / "summary.parquet")["status"] == "ok").all()
