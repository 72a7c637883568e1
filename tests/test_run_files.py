"""One real CLI run and its files: layout, units, manifest, summary; determinism across
processes; an interrupted run leaves complete files that say so."""

import json
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from centipede.controller import RULES
from centipede.recording import BODY_SCHEMA, EVENTS_SCHEMA, LEGS_SCHEMA
from conftest import REPO, run_cli

RULE_PHASES = {"A1": (0, 1), "B1": (0, 1), "A2": (1, 0), "B2": (1, 0), "C1": (1, 2),
               "C2": (2, 1), "C3": (2, 0)}


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "run"
    res = run_cli("robot.n_legs=10", "sim.duration=2", "seed=5", f"hydra.run.dir={out}")
    assert res.returncode == 0, res.stderr
    return out


def test_run_directory_holds_the_documented_files(cli_run):
    names = sorted(p.name for p in cli_run.iterdir() if not p.name.startswith("."))
    assert names == ["body.parquet", "events.parquet", "legs.parquet", "manifest.json",
                     "metrics.parquet", "robot.urdf", "run.log", "summary.json",
                     "terrain_events.parquet"]
    assert pq.read_schema(cli_run / "legs.parquet").remove_metadata() == LEGS_SCHEMA
    assert pq.read_schema(cli_run / "body.parquet").remove_metadata() == BODY_SCHEMA
    assert pq.read_schema(cli_run / "events.parquet").remove_metadata() == EVENTS_SCHEMA


def test_tables_are_consistent(cli_run):
    legs = pd.read_parquet(cli_run / "legs.parquet")
    body = pd.read_parquet(cli_run / "body.parquet")
    events = pd.read_parquet(cli_run / "events.parquet")
    times = np.sort(legs["t"].unique())
    np.testing.assert_allclose(times, np.arange(len(times)) * 0.01, atol=1e-12)
    assert times[-1] == pytest.approx(2.0)
    assert len(legs) == len(times) * 10 and set(legs["leg"]) == set(range(1, 11))
    assert len(body) == len(times) * 21
    assert (body["point"] == "T").sum() == len(times) * 11
    # contact is N_i > N_contact, in newtons
    np.testing.assert_array_equal(legs["contact"], legs["normal_force"] > 4.0e-4)
    assert set(events["rule"]) <= set(RULES)
    for rule, (src, dst) in RULE_PHASES.items():
        e = events[events["rule"] == rule]
        assert (e["from"] == src).all() and (e["to"] == dst).all(), rule
    assert not events.loc[events["leg"] == 1, "rule"].str.startswith("C").any()


def test_manifest_and_summary(cli_run):
    manifest = json.loads((cli_run / "manifest.json").read_text())
    summary = json.loads((cli_run / "summary.json").read_text())
    assert manifest["status"] == summary["status"] == "ok"
    assert manifest["seed"] == 5 and manifest["config"]["robot"]["n_legs"] == 10
    assert set(manifest["packages"]) >= {"python", "numpy", "pybullet", "hydra-core"}
    assert manifest["git"] is None or len(manifest["git"]["commit"]) == 40
    engine = manifest["physics_engine_parameters"]
    assert engine["fixedTimeStep"] == pytest.approx(2e-4)
    assert engine["gravityAccelerationZ"] == pytest.approx(-9810.0)   # mm/s²
    assert manifest["units"]["normal_force"] == "N"
    assert manifest["wall_clock_start"] < manifest["wall_clock_end"]
    for key in ("sim_time", "wall_time", "real_time_factor", "distance", "mean_speed",
                "min_legs_in_contact", "mean_legs_in_contact", "rule_counts"):
        assert summary[key] is not None, key
    assert summary["sim_time"] == pytest.approx(2.0)
    assert summary["distance"] == pytest.approx(summary["mean_speed"] * 2.0)


def test_same_config_and_seed_give_identical_files_across_processes(tmp_path):
    runs = []
    for name in ("a", "b"):
        res = run_cli("robot.n_legs=6", "sim.duration=1", "seed=11",
                      f"hydra.run.dir={tmp_path / name}")
        assert res.returncode == 0, res.stderr
        runs.append(tmp_path / name)
    for table in ("legs.parquet", "body.parquet", "events.parquet"):
        assert (runs[0] / table).read_bytes() == (runs[1] / table).read_bytes(), table
    other = run_cli("robot.n_legs=6", "sim.duration=1", "seed=12",
                    f"hydra.run.dir={tmp_path / 'c'}")
    assert other.returncode == 0
    assert (tmp_path / "c" / "legs.parquet").read_bytes() != (runs[0] / "legs.parquet").read_bytes()


def test_sigterm_stops_a_run_with_complete_files(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, "-m", "experiments.run", "robot.n_legs=6",
                             "sim.duration=60", f"hydra.run.dir={out}"], cwd=REPO,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    partial = out / "legs.arrows.partial"
    while time.time() < deadline and (not partial.exists() or partial.stat().st_size < 20_000):
        time.sleep(0.2)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode != 0
    summary = json.loads((out / "summary.json").read_text())
    manifest = json.loads((out / "manifest.json").read_text())
    assert summary["status"] == manifest["status"] == "interrupted"
    assert "SIGTERM" in summary["reason"]
    assert not list(out.glob("*.partial"))
    legs = pd.read_parquet(out / "legs.parquet")
    assert 0.5 < legs["t"].max() < 60.0


def test_run_writes_its_own_report_when_asked(tmp_path):
    out = tmp_path / "run"
    res = run_cli("robot.n_legs=6", "sim.duration=1", "report=true", f"hydra.run.dir={out}")
    assert res.returncode == 0, res.stderr
    html = (out / "report" / "index.html").read_text()
    assert "snapshots.png" in html and (out / "report" / "snapshots.png").stat().st_size > 0
