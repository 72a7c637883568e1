"""Recorded tables are complete or say they are not, and a killed run's data survives."""

import shutil

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from centipede.recording import (
    EVENTS_SCHEMA,
    PARTIAL_SUFFIX,
    Recorder,
    TableStream,
    recover_partial,
)


def _legs_columns(n, k):
    return {
        "phase": np.full(n, k % 3),
        "wait": np.zeros(n, bool),
        "foot_x": np.full(n, k * 1e-3),
        "foot_z": np.zeros(n),
        "x_l": np.zeros(n),
        "normal_force": np.zeros(n),
        "contact": np.zeros(n, bool),
        "cmd_angular_velocity": np.zeros(n),
        "cmd_length": np.zeros(n),
        "natural_angle": np.zeros(n),
        "leg_angle": np.zeros(n),
        "leg_length": np.zeros(n),
    }


def test_closed_recorder_leaves_only_parquet(tmp_path):
    rec = Recorder(tmp_path, n_legs=3, batch_samples=4)
    for k in range(10):
        rec.sample(k * 0.01, _legs_columns(3, k), np.zeros((7, 2)), np.zeros(7))
    rec.close()
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "body.parquet",
        "events.parquet",
        "legs.parquet",
        "terrain_events.parquet",
    ]
    legs = pq.read_table(tmp_path / "legs.parquet").to_pandas()
    assert len(legs) == 30 and list(legs["leg"][:3]) == [1, 2, 3]
    np.testing.assert_allclose(legs["t"].unique(), np.arange(10) * 0.01)
    np.testing.assert_allclose(legs.groupby("t")["foot_x"].first(), np.arange(10) * 1e-3)
    body = pq.read_table(tmp_path / "body.parquet").to_pandas()
    assert list(body["point"][:7]) == ["T", "C", "T", "C", "T", "C", "T"]
    assert list(body["index"][:7]) == [1, 1, 2, 2, 3, 3, 4]


def test_killed_run_is_recovered_up_to_its_last_batch(tmp_path):
    rec = Recorder(tmp_path, n_legs=2, batch_samples=5)
    for k in range(12):  # two full batches reach the disk, 2 samples don't
        rec.sample(k * 0.01, _legs_columns(2, k), np.zeros((5, 2)), np.zeros(5))
    killed = tmp_path / "killed"
    killed.mkdir()
    for p in tmp_path.glob(f"*{PARTIAL_SUFFIX}"):  # the files as a SIGKILL would leave them
        shutil.copy(p, killed / p.name)
    rec.close()
    assert not list(killed.glob("*.parquet"))
    written = recover_partial(killed)
    assert {p.name for p in written} == {
        "legs.parquet",
        "body.parquet",
        "events.parquet",
        "terrain_events.parquet",
    }
    legs = pq.read_table(killed / "legs.parquet").to_pandas()
    assert len(legs) == 10 * 2
    assert not list(killed.glob(f"*{PARTIAL_SUFFIX}"))


def test_stream_cut_mid_batch_keeps_the_complete_batches(tmp_path):
    stream = TableStream(tmp_path, "events", EVENTS_SCHEMA)
    batch = {
        "t": np.arange(50) * 1.0,
        "leg": np.ones(50, np.int16),
        "from": np.zeros(50, np.int8),
        "to": np.ones(50, np.int8),
        "rule": np.array(["B1"] * 50, dtype=object),
        "foot_x": np.zeros(50),
        "foot_z": np.zeros(50),
        "x_l": np.zeros(50),
    }
    stream.write(batch)
    size_one = stream.partial_path.stat().st_size
    stream.write(batch)
    data = stream.partial_path.read_bytes()
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / f"events{PARTIAL_SUFFIX}").write_bytes(data[: size_one + 100])  # second batch torn
    recover_partial(cut)
    table = pq.read_table(cut / "events.parquet")
    assert table.num_rows == 50
    assert table.schema.remove_metadata() == EVENTS_SCHEMA
    assert isinstance(table.column("rule").type, type(pa.string()))


def test_arrow_returns_freed_memory_unless_the_user_chose_a_pool():
    """Importing the package makes Arrow use the system allocator (its default,
    mimalloc, kept ≈ 20 MB of freed table memory in a 20 s run: issue 9's ≤ 250 MB
    peak, `centipede/__init__.py`); a pool the user set in the environment stays."""
    import os
    import subprocess
    import sys

    code = "import centipede, pyarrow; print(pyarrow.default_memory_pool().backend_name)"
    env = {k: v for k, v in os.environ.items() if k != "ARROW_DEFAULT_MEMORY_POOL"}
    ours = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert ours.stdout.strip() == "system", ours.stderr
    env["ARROW_DEFAULT_MEMORY_POOL"] = "mimalloc"
    theirs = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert theirs.stdout.strip() == "mimalloc", theirs.stderr
