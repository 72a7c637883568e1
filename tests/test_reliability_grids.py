"""Issue 10, "grids that never mix experiments": unsafe sweep values, a sweep folder
reused for another sweep, resume after the config changed (docs/reliability.md). The
multirun's exit status with failed jobs is held by tests/test_grids.py."""

from __future__ import annotations

import json
import subprocess
import sys

import pandas as pd
from conftest import REPO

from experiments.naming import MAX_NAME, job_dir_name

CHEAP = ("robot.n_legs=6", "sim.duration=0.3", "hydra.launcher.n_jobs=1")


def grid_cli(*args: str) -> tuple[subprocess.CompletedProcess, str]:
    res = subprocess.run(
        [sys.executable, "-m", "experiments.run", "-m", *args],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
    )
    return res, res.stdout + res.stderr


def test_job_dir_names_are_safe_short_and_distinct():
    assert job_dir_name("seed=1,sim.duration=2") == "seed=1,sim.duration=2"  # unchanged
    names = [
        job_dir_name(o)
        for o in (
            "terrain.name=a/b",
            "terrain.name=a_b",
            "terrain.name=../../../x",
            "x=" + "9" * 300,
            "x=" + "9" * 299 + "8",
        )
    ]
    assert len(set(names)) == len(names)
    for name in names:
        assert "/" not in name and ".." not in name and len(name) <= MAX_NAME


def test_unsafe_values_stay_in_the_sweep_a_reused_folder_is_refused_and_resume_reruns_a_changed_job(
    tmp_path,
):
    sweep = tmp_path / "grid"
    res, out = grid_cli("terrain.name=a/b,../../../x", *CHEAP, f"hydra.sweep.dir={sweep}")
    assert res.returncode == 0, out
    jobs = sorted(p for p in sweep.iterdir() if (p / ".hydra").is_dir())
    assert len(jobs) == 2 and not list(tmp_path.glob("x*"))  # nothing outside the sweep
    table = pd.read_parquet(sweep / "summary.parquet")
    assert sorted(table["terrain.name"]) == ["../../../x", "a/b"]
    assert (table["status"] == "ok").all()

    res, out = grid_cli("seed=1,2", *CHEAP, f"hydra.sweep.dir={sweep}")  # another sweep
    assert res.returncode == 2 and "holds another sweep" in out, out
    assert sorted(p for p in sweep.iterdir() if (p / ".hydra").is_dir()) == jobs

    # The first job was run with another config (as if a yaml was edited since): resume
    # runs it again, and skips the other.
    manifest_path = jobs[0] / "manifest.json"
    manifest = json.loads(manifest_path.read_text())
    manifest["config"]["controller"]["v_stance"] = 4.0
    manifest_path.write_text(json.dumps(manifest))
    res, out = grid_cli(
        "terrain.name=a/b,../../../x", *CHEAP, f"hydra.sweep.dir={sweep}", "resume=true"
    )
    assert res.returncode == 0, out
    assert out.count("is finished (status ok), skipped") == 1
    assert "holds a finished run of another config (controller.v_stance: 4.0 → 5.0)" in out
    rerun = json.loads(manifest_path.read_text())
    assert rerun["config"]["controller"]["v_stance"] == 5.0 and rerun["status"] == "ok"
