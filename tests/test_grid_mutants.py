"""The grid's bookkeeping in-process, on hand-made sweep directories (the real grids in
test_grids run it in subprocesses, out of the mutation campaign's sight): progress
counts, the callbacks' log lines and failures, the task's objective value."""

import json
import logging
import math

import pandas as pd
import pyarrow.parquet as pq
import pytest
from hydra.conf import HydraConf
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import OmegaConf

from experiments.callbacks import GridCallback, progress
from experiments.run import _objective

#: job number → (status written to summary.json, or None: a job that has only started)
JOBS = {0: "ok", 1: "error", 2: "diverged", 3: None, 4: "invalid_config"}


def sweep(tmp_path):
    """Five job directories as Hydra and the runs leave them, and a sixth job expected
    by multirun.yaml that never started."""
    root = tmp_path / "grid"
    for num, status in JOBS.items():
        job = root / f"{num}_seed={num}"
        (job / ".hydra").mkdir(parents=True)
        (job / ".hydra" / "overrides.yaml").write_text(f"- seed={num}\n")
        (job / "manifest.json").write_text(json.dumps({"status": "running"}))
        if status is not None:
            summary = {
                "status": status,
                "reason": None if status == "ok" else status,
                "speed": 0.01 * num,
                "complete": True,  # the completion marker a finished run writes last
            }
            (job / "summary.json").write_text(json.dumps(summary))
    multirun = {
        "hydra": {
            "sweeper": {
                "_target_": "hydra._internal.core_plugins.basic_sweeper.BasicSweeper",
                "params": None,
            },
            "overrides": {"task": ["seed=0,1,2,3,4,5"]},
        }
    }
    (root / "multirun.yaml").write_text(OmegaConf.to_yaml(multirun))
    return root


def test_progress_counts_finished_jobs_and_names_the_failures(tmp_path):
    p = progress(sweep(tmp_path))
    # done: every job with a summary (ok, error, diverged, invalid_config); job 3 runs,
    # job 5 is missing; failures: the statuses that are not results
    assert p == {"done": 4, "total": 6, "failed": [(1, "error"), (4, "invalid_config")]}


@pytest.fixture
def hydra_multirun(tmp_path):
    def configure(sweep_dir, mode=RunMode.MULTIRUN):
        hydra = OmegaConf.structured(HydraConf)
        hydra.mode = mode
        hydra.sweep.dir = str(sweep_dir)
        cfg = OmegaConf.create({"hydra": hydra})
        HydraConfig.instance().set_config(cfg)
        return cfg

    yield configure
    HydraConfig.instance().cfg = None


def test_job_end_logs_the_progress(tmp_path, hydra_multirun, caplog):
    root = sweep(tmp_path)
    cfg = hydra_multirun(root)
    with caplog.at_level(logging.INFO, logger="experiments.grid"):
        GridCallback().on_job_end(cfg, None)
    assert caplog.messages == [
        f"grid {root}: 4/6 jobs done, 2 failed (job 1 error, job 4 invalid_config)"
    ]


def test_job_end_says_none_failed(tmp_path, hydra_multirun, caplog):
    root = sweep(tmp_path)
    for num in (1, 4):
        (next(root.glob(f"{num}_*")) / "summary.json").write_text(
            '{"status": "ok", "complete": true}'
        )
    cfg = hydra_multirun(root)
    with caplog.at_level(logging.INFO, logger="experiments.grid"):
        GridCallback().on_job_end(cfg, None)
    assert caplog.messages == [f"grid {root}: 4/6 jobs done, 0 failed (none)"]


def test_job_end_is_silent_outside_a_grid_and_never_fails_a_job(tmp_path, hydra_multirun, caplog):
    cfg = hydra_multirun(sweep(tmp_path), mode=RunMode.RUN)
    with caplog.at_level(logging.INFO, logger="experiments.grid"):
        GridCallback().on_job_end(cfg, None)
    assert caplog.messages == []
    cfg = hydra_multirun(tmp_path / "no such sweep")  # progress cannot be counted
    with caplog.at_level(logging.INFO, logger="experiments.grid"):
        GridCallback().on_job_end(cfg, None)
    assert caplog.messages == ["could not count the grid's progress"]


def test_multirun_end_aggregates_and_reports_the_failures(tmp_path, hydra_multirun, caplog):
    root = sweep(tmp_path)
    cfg = hydra_multirun(root)
    with caplog.at_level(logging.INFO, logger="experiments.grid"):
        with pytest.raises(SystemExit) as stop:  # a grid with failed jobs exits 1
            GridCallback().on_multirun_end(cfg)
    assert stop.value.code == 1
    table = pd.read_parquet(root / "summary.parquet")
    assert "__index_level_0__" not in pq.read_schema(root / "summary.parquet").names
    assert list(table["status"]) == [
        "ok",
        "error",
        "diverged",
        "running",
        "invalid_config",
        "missing",
    ]
    assert (root / "report" / "index.html").is_file()
    assert caplog.messages[0] == (
        f"grid {root} finished: 6 jobs, 4 failed; "
        f"{root / 'summary.parquet'}; report "
        f"{root / 'report' / 'index.html'}"
    )
    # every job without a result is listed: error, running, invalid_config, missing
    listed = caplog.messages[1].splitlines()
    assert listed[0] == f"grid {root}: 4 of 6 jobs failed:"
    assert [line.split(":")[0] for line in listed[1:]] == [
        "  job 1 error",
        "  job 3 running",
        "  job 4 invalid_config",
        "  job 5 missing",
    ]
    assert [r.levelname for r in caplog.records] == ["INFO", "ERROR"]


def test_a_failed_aggregation_is_logged_and_raised(tmp_path, hydra_multirun, caplog):
    missing = tmp_path / "no such sweep"
    cfg = hydra_multirun(missing)
    with caplog.at_level(logging.INFO, logger="experiments.grid"):
        with pytest.raises(SystemExit) as stop:  # Hydra would only warn on an exception
            GridCallback().on_multirun_end(cfg)
    assert stop.value.code == 1 and isinstance(stop.value.__cause__, FileNotFoundError)
    assert caplog.messages == [
        f"grid {missing}: the aggregation failed; run `python -m "
        f"experiments.aggregate {missing}` to retry it"
    ]
    assert caplog.records[0].levelname == "ERROR"


@pytest.mark.parametrize("value, expect", [(0.25, 0.25), (3, 3.0), (-1.5, -1.5)])
def test_objective_is_the_summary_number(value, expect):
    assert _objective({"speed": value}, "speed") == expect


@pytest.mark.parametrize(
    "summary",
    [
        {},
        {"speed": None},
        {"speed": "fast"},
        {"speed": math.nan},
        {"speed": math.inf},
        {"distance": 1.0},
    ],
)
def test_objective_of_a_run_without_that_number_is_nan(summary):
    assert math.isnan(_objective(summary, "speed"))


def test_an_objective_missing_from_a_finished_run_says_so(caplog):
    """A key no summary has (a typo) scores NaN on every trial: each finished run
    says so, with the names it could have meant; a run that failed before its metrics
    (no "ok") stays quiet, its NaN is its failure."""
    with caplog.at_level("ERROR"):
        assert math.isnan(_objective({"status": "ok", "speed": 0.04}, "sped"))
    assert len(caplog.records) == 1
    message = caplog.records[0].getMessage()
    assert "objective=sped is not in the run's summary" in message
    assert "animal_distance" in message and "speed" in message
    caplog.clear()
    with caplog.at_level("ERROR"):
        assert math.isnan(_objective({"status": "diverged"}, "speed"))
        assert _objective({"status": "ok", "speed": 0.04}, "speed") == 0.04
    assert caplog.records == []
