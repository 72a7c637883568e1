"""The run's seed reaches its terrain, and resume re-runs every job that did not finish
(issue 15). Short in-process runs (6 legs, 50 ms) and hand-made run directories."""

import json

import numpy as np
import pandas as pd
import pytest
from conftest import compose_config, run_cli

from centipede.manifest import write_json
from centipede.run_dir import _sha256
from centipede.simulation import run
from experiments.run import config_differences, finished_summary
from terrains import build_terrain

SHORT = ("robot.n_legs=6", "sim.duration=0.05")


def test_two_seeds_give_different_rough_terrain_equal_to_build_terrain(tmp_path):
    """The layout a run records (manifest.json → terrain_layout) is exactly
    build_terrain(cfg.terrain, seed) for its own seed, and two seeds give two different
    rough grounds: every block height is drawn, so two seeds sharing one is a
    probability-zero event."""
    layouts = {}
    for seed in (1, 2):
        cfg = compose_config("terrain=rough", *SHORT, f"seed={seed}")
        summary = run(cfg, tmp_path / str(seed))
        assert summary["status"] == "ok", summary.get("reason")
        recorded = json.loads((tmp_path / str(seed) / "manifest.json").read_text())
        layouts[seed] = recorded["terrain_layout"]
        assert layouts[seed] == build_terrain(cfg.terrain, seed).layout()
    tops = {
        s: np.array([p["top"] for p in lay if p["name"].startswith("bump")])
        for s, lay in layouts.items()
    }
    assert tops[1].size == tops[2].size == 20
    assert np.all(tops[1] != tops[2])
    cfg = compose_config("terrain=rough")
    heights = tops[1] - cfg.terrain.top
    assert np.all((heights >= cfg.terrain.height_min) & (heights <= cfg.terrain.height))


#: The tables a finished run's summary vouches for (rows and SHA-256,
#: `centipede.run_dir.verify_tables`), and the summary itself.
TABLES = ("legs", "body", "events")
FINISHED_FILES = ("summary.json",) + tuple(f"{t}.parquet" for t in TABLES)


def _run_dir(path, status, missing=()):
    """A run directory as a run leaves it: its tables, then summary.json with ``status``,
    its completion marker and the tables' records (written last, as a run does)."""
    path.mkdir(parents=True)
    write_json(path / "manifest.json", {"status": status})
    records = {}
    for table in TABLES:
        (path / f"{table}.parquet").write_text("{}")
        records[table] = {"rows": 0, "sha256": _sha256(path / f"{table}.parquet")}
    if "summary.json" not in missing:
        write_json(
            path / "summary.json",
            {"status": status, "reason": None, "complete": True, "tables": records},
        )
    for name in missing:
        if name != "summary.json":
            (path / name).unlink()
    return path


@pytest.mark.parametrize("status", ["ok", "diverged"])
def test_finished_runs_are_recognised(tmp_path, status):
    summary = finished_summary(_run_dir(tmp_path / "r", status))
    assert summary is not None
    assert (summary["status"], summary["reason"], summary["complete"]) == (status, None, True)


@pytest.mark.parametrize("status", ["error", "interrupted", "invalid_config", "running"])
def test_a_run_that_recorded_its_tables_but_did_not_finish_is_not_finished(tmp_path, status):
    assert finished_summary(_run_dir(tmp_path / "r", status)) is None


@pytest.mark.parametrize("missing", FINISHED_FILES)
def test_a_run_missing_any_file_is_not_finished(tmp_path, missing):
    assert finished_summary(_run_dir(tmp_path / "r", "ok", missing=(missing,))) is None


def test_a_run_with_a_torn_summary_is_not_finished(tmp_path):
    path = _run_dir(tmp_path / "r", "ok")
    (path / "summary.json").write_text('{"status": "o')
    assert finished_summary(path) is None


def test_resume_reruns_a_job_that_failed_after_recording(tmp_path):
    """A run that wrote all its tables, then failed (status "error"), is run again by
    resume=true and ends "ok" with fresh tables; a finished one is left untouched."""
    out = tmp_path / "run"
    res = run_cli(*SHORT, f"hydra.run.dir={out}")
    assert res.returncode == 0, res.stderr
    summary = json.loads((out / "summary.json").read_text())
    write_json(out / "summary.json", dict(summary, status="error", reason="after recording"))
    (out / "legs.parquet").write_bytes(b"stale")
    res = run_cli(*SHORT, "resume=true", f"hydra.run.dir={out}")
    assert res.returncode == 0, res.stderr
    assert json.loads((out / "summary.json").read_text())["status"] == "ok"
    assert len(pd.read_parquet(out / "legs.parquet")) == 6 * 6  # 6 samples × 6 legs
    stamp = (out / "legs.parquet").stat().st_mtime_ns
    res = run_cli(*SHORT, "resume=true", f"hydra.run.dir={out}")
    assert res.returncode == 0, res.stderr
    assert (out / "legs.parquet").stat().st_mtime_ns == stamp


def test_resume_says_which_settings_differ_from_the_finished_run():
    """The warning of a job run again names what changed, a setting the stored run did
    not have (an upgrade that added it) shown as absent; nested keys dotted."""
    stored = {"seed": 0, "engine": {"name": "mujoco"}, "controller": {"beta": 0.5}}
    requested = {
        "seed": 0,
        "engine": {"name": "mujoco", "tree_root": "head"},
        "controller": {"beta": 0.6},
    }
    assert config_differences(stored, requested) == [
        "controller.beta: 0.5 → 0.6",
        "engine.tree_root: (absent) → 'head'",
    ]
    assert config_differences(requested, requested) == []
    assert config_differences({"a": [1, 2]}, {"a": [1, 3]}) == ["a: [1, 2] → [1, 3]"]
