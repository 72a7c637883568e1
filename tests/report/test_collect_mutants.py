"""`collect` and its helpers on hand-made sweep folders whose rows are known exactly
(mutation campaign, docs/testing.md): job numbers from the directory's own record or
its name, expected jobs of the basic sweeper, typed overrides, flattened summaries."""

import json
from pathlib import Path

import pandas as pd
from hydra.core.override_parser.overrides_parser import OverridesParser
from omegaconf import OmegaConf

from centipede.design import design_jobs
from centipede.report.multirun import (
    _scalars,
    collect,
    expected_jobs,
    job_directories,
    job_state,
    parse_overrides,
    swept_parameters,
)


def _job(sweep: Path, name: str, overrides: list[str], summary: dict | None = None) -> Path:
    """A job directory; with ``summary``, a finished run whose manifest agrees with it
    (a summary without the completion marker counts as complete then)."""
    d = sweep / name
    (d / ".hydra").mkdir(parents=True)
    (d / ".hydra" / "overrides.yaml").write_text("".join(f"- {o}\n" for o in overrides))
    if summary is not None:
        (d / "manifest.json").write_text(json.dumps({"status": summary["status"]}))
        (d / "summary.json").write_text(json.dumps(summary))
    return d


def _hydra_record(job_dir: Path, num: str) -> None:
    (job_dir / ".hydra" / "hydra.yaml").write_text(f"hydra:\n  job:\n    num: {num}\n")


def _multirun_yaml(sweep: Path, target: str, params: str = "null", task=("seed=0,1",)) -> None:
    tasks = "".join(f"    - {t}\n" for t in task)
    (sweep / "multirun.yaml").write_text(
        f"hydra:\n  sweeper:\n    _target_: {target}\n    params: {params}\n"
        f"  overrides:\n    task:\n{tasks}"
    )


BASIC = "hydra._internal.core_plugins.basic_sweeper.BasicSweeper"


def test_the_job_number_is_the_record_s_then_the_name_s(tmp_path):
    sweep = tmp_path / "sweep"
    a = _job(sweep, "7_seed=0", ["seed=0"])
    _hydra_record(a, "3")  # the record wins over the name
    b = _job(sweep, "5_seed=1", ["seed=1"])
    _hydra_record(b, "[not a number")  # unreadable: the name
    _job(sweep, "9_seed=2", ["seed=2"])
    _job(sweep, "notes", ["seed=3"])  # no number anywhere: not a job
    (sweep / "11_no_hydra").mkdir()
    assert job_directories(sweep) == {3: a, 5: b, 9: sweep / "9_seed=2"}


def test_two_directories_with_one_number_are_mixed_and_the_first_is_kept(tmp_path):
    sweep = tmp_path / "sweep"
    _job(sweep, "0_a", ["seed=0"], {"status": "ok", "speed": 1.0})
    _job(sweep, "0_b", ["seed=1"], {"status": "ok", "speed": 2.0})
    assert job_directories(sweep) == {0: sweep / "0_a"}
    df = collect(sweep)
    assert df["job"].tolist() == [0] and df.loc[0, "job_dir"] == "0_a"
    assert df.loc[0, "status"] == "mixed"
    assert df.loc[0, "reason"] == (
        "directories ['0_a', '0_b'] all say they are job 0: two sweeps share this folder"
    )
    assert df.loc[0, "seed"] == 0


def test_expected_jobs_of_the_basic_sweeper_with_params_and_task(tmp_path):
    _multirun_yaml(tmp_path, BASIC, params="{controller.beta: '1e-3,2e-3'}", task=("seed=0,1",))
    assert expected_jobs(tmp_path) == [
        ["controller.beta=0.001", "seed=0"],
        ["controller.beta=0.001", "seed=1"],
        ["controller.beta=0.002", "seed=0"],
        ["controller.beta=0.002", "seed=1"],
    ]


def test_expected_jobs_are_unknown_for_other_sweepers_and_unparsable_sweeps(tmp_path):
    assert expected_jobs(tmp_path) is None  # no multirun.yaml
    _multirun_yaml(tmp_path, "hydra_plugins.hydra_optuna_sweeper.optuna_sweeper.OptunaSweeper")
    assert expected_jobs(tmp_path) is None
    _multirun_yaml(tmp_path, BASIC, task=("seed=glob(*)",))
    assert expected_jobs(tmp_path) is None


def test_collect_lists_expected_jobs_without_a_directory(tmp_path):
    sweep = tmp_path / "sweep"
    _job(sweep, "1_seed=1", ["seed=1"], {"status": "ok", "speed": 0.05})
    _multirun_yaml(sweep, BASIC, task=("seed=0,1,2",))
    df = collect(sweep)
    assert df["job"].tolist() == [0, 1, 2]
    assert df["seed"].tolist() == [0, 1, 2]
    assert df["status"].tolist() == ["missing", "ok", "missing"]
    assert df["job_dir"].tolist()[1] == "1_seed=1" and pd.isna(df["job_dir"][0])
    assert df.loc[1, "speed"] == 0.05 and pd.isna(df.loc[0, "speed"])
    assert df.attrs["parameters"] == ["seed"]


def test_an_empty_sweep_gives_the_leading_columns(tmp_path):
    df = collect(tmp_path)
    assert df.empty and list(df.columns) == ["job", "job_dir", "status", "reason"]
    assert df.attrs["parameters"] == []


def test_overrides_are_typed_as_hydra_types_them():
    assert parse_overrides(
        [
            "seed=3",
            "terrain.width=0.008",
            "+robot.n_legs=8",
            "~sim.record_dt=0.01",
            "controller=reflex",
            "terrain.widths=[0.004,0.006]",
            "robot.profile={a: 1}",
            "bad==override]",
        ]
    ) == {
        "seed": 3,
        "terrain.width": 0.008,
        "robot.n_legs": 8,
        "sim.record_dt": 0.01,
        "controller": "reflex",
        "terrain.widths": [0.004, 0.006],
        "robot.profile": "{a: 1}",
        "bad": "=override]",
    }


def test_summary_scalars_are_flattened_and_lists_joined_or_dropped():
    assert _scalars(
        {
            "speed": 0.05,
            "rule_counts": {"B1": 3, "nested": {"x": 1}},
            "metric_warnings": ["a", "b"],
            "validity_failures": ["stall", "airborne"],
            "crossing_validity_failures": None,
            "support_histogram": [0.5, 0.5],
            "lost_legs": (1, 2),
            "traceback": "Traceback ...",
            "converged": None,
        }
    ) == {
        "speed": 0.05,
        "rule_counts.B1": 3,
        "rule_counts.nested.x": 1,
        "metric_warnings": "a; b",
        "validity_failures": "stall, airborne",
        "crossing_validity_failures": "",
        "converged": None,
    }


def test_job_state_leaves_out_the_run_s_own_bookkeeping(tmp_path):
    d = _job(
        tmp_path,
        "0_x",
        ["seed=0"],
        {"status": "diverged", "reason": "NaN at t = 1 s", "tables": {}, "speed": 0.01},
    )
    assert job_state(d) == {"status": "diverged", "reason": "NaN at t = 1 s", "speed": 0.01}
    assert job_state(None) == {"status": "missing", "reason": "not started (no directory)"}
    marked = _job(tmp_path, "1_x", ["seed=1"], {"status": "ok", "complete": True, "speed": 0.02})
    assert job_state(marked) == {"status": "ok", "reason": None, "speed": 0.02}


def test_a_table_without_parameters_has_none_swept():
    assert swept_parameters(pd.DataFrame({"seed": [0, 1]})) == []


def test_a_key_set_by_some_jobs_only_is_swept():
    """The jobs without the key ran at their config's default, which the table cannot
    compare with the value the others set: two conditions (see `swept_parameters`)."""
    df = pd.DataFrame({"seed": [0, 0], "terrain.width": [0.008, None]})
    df.attrs["parameters"] = ["seed", "terrain.width"]
    assert swept_parameters(df) == ["terrain.width"]
    df.loc[1, "terrain.width"] = 0.008
    assert swept_parameters(df) == []


def test_job_state_checks_the_recorded_tables_unless_told_not_to(tmp_path):
    d = _job(
        tmp_path,
        "0_x",
        ["seed=0"],
        {"status": "ok", "tables": {"legs": {"rows": 3, "sha256": "0" * 64}}},
    )
    assert job_state(d) == {
        "status": "corrupt",
        "reason": "legs.parquet is missing (3 rows were recorded)",
    }
    assert job_state(d, verify=False) == {"status": "ok", "reason": None}


def test_collect_passes_verify_to_every_job(tmp_path):
    """A job whose summary records a table that is not there: corrupt when the tables
    are checked (the default), ok in a progress count (``verify=False``)."""
    sweep = tmp_path / "sweep"
    _job(
        sweep,
        "0_x",
        ["seed=0"],
        {"status": "ok", "tables": {"legs": {"rows": 3, "sha256": "0" * 64}}},
    )
    assert collect(sweep)["status"].tolist() == ["corrupt"]
    assert collect(sweep, verify=False)["status"].tolist() == ["ok"]


def test_overrides_hydra_cannot_parse_keep_their_text_under_the_plain_key(tmp_path):
    """An append ("+") override with an unclosed list: the key without its "+", the
    value as written; a dict value keeps its whole text, "=" inside it included."""
    assert parse_overrides(["+sim.note=[unclosed", 'controller.extra={tag: "a=b"}']) == {
        "sim.note": "[unclosed",
        "controller.extra": '{tag: "a=b"}',
    }


def test_a_design_sweep_expects_its_points_times_the_command_line(tmp_path):
    """A design sweeper's multirun.yaml (its ``design`` resolved: the seed below is an
    interpolation): the jobs are `design_jobs` of the design and the task overrides,
    3 trajectories of 3 points × 2 seeds = 18."""
    design = {
        "method": "morris",
        "trajectories": 3,
        "seed": "${.trajectories}",
        "levels": 4,
        "parameters": {"controller.v_stance": [1.0, 2.0], "robot.leg_stiffness": [5.0, 10.0]},
    }
    sweep = tmp_path / "sweep"
    sweep.mkdir()
    OmegaConf.save(
        {
            "hydra": {
                "sweeper": {"_target_": "centipede.design.DesignSweeper", "design": design},
                "overrides": {"task": ["seed=0,1"]},
            }
        },
        sweep / "multirun.yaml",
    )
    jobs = expected_jobs(sweep)
    assert jobs == design_jobs({**design, "seed": 3}, ["seed=0,1"], OverridesParser.create())
    assert jobs is not None and len(jobs) == 18
