"""`load_run` on hand-written run directories (issue 15): which columns it keeps, in
which order, with which dtypes, and what it says about the directory.

Every file is written with pyarrow from the recorder's own schemas
(`centipede.recording.SCHEMAS`), two rows each, so every value read back is known
exactly (no tolerance: Parquet stores float64 bit for bit).
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from centipede.analysis.run_files import TABLE_COLUMNS, load_run
from centipede.recording import SCHEMAS

#: Two rows of every recorded column (SI: s, m, N, rad, rad/s).
ROWS: dict[str, dict[str, list]] = {
    "legs": {
        "t": [0.0, 0.01],
        "leg": [1, 2],
        "phase": [0, 1],
        "wait": [False, True],
        "foot_x": [0.004, 0.012],
        "foot_z": [0.0, 0.0015],
        "x_l": [-0.001, 0.0025],
        "normal_force": [0.0125, 0.0],
        "contact": [True, False],
        "lost": [False, False],
        "cmd_angular_velocity": [5.0, -5.0],
        "cmd_length": [0.008, 0.006],
        "natural_angle": [0.1, -0.2],
        "leg_angle": [0.11, -0.19],
        "leg_length": [0.0079, 0.0061],
    },
    "body": {
        "t": [0.0, 0.0],
        "point": ["T", "C"],
        "index": [1, 1],
        "x": [0.0, 0.002],
        "z": [0.003, 0.0031],
        "normal_force": [0.0, 0.001],
    },
    "events": {
        "t": [0.25, 0.5],
        "leg": [2, 1],
        "from": [0, 1],
        "to": [1, 0],
        "rule": ["A1", "B2"],
        "foot_x": [0.01, 0.02],
        "foot_z": [0.0, 0.0],
        "x_l": [-0.0046, 0.0046],
    },
    "terrain_events": {
        "t": [1.0, 3.0],
        "event": ["remove", "restore"],
        "piece": ["scaffold_1", "scaffold_1"],
        "x_start": [0.1, 0.1],
        "x_end": [0.15, 0.15],
        "top": [0.0, 0.002],
    },
}

MANIFEST = {"status": "ok", "config": {"robot": {"n_legs": 2}, "seed": 3}}
SUMMARY = {"status": "diverged", "reason": "joint speed", "t_stop": 0.02}


def _write(run_dir: Path, names=tuple(ROWS)) -> Path:
    run_dir.mkdir(parents=True)
    for name in names:
        table = pa.Table.from_pydict(ROWS[name], schema=SCHEMAS[name])
        pq.write_table(table, run_dir / f"{name}.parquet")
    (run_dir / "manifest.json").write_text(json.dumps(MANIFEST))
    (run_dir / "summary.json").write_text(json.dumps(SUMMARY))
    return run_dir


@pytest.fixture
def full_run(tmp_path: Path) -> Path:
    return _write(tmp_path / "run")


def test_every_file_is_read_and_the_directory_named(full_run):
    """A complete directory, given as text: nothing missing, the JSON files as written,
    the directory a Path to it; the status is the summary's (the run's last word)."""
    tables = load_run(str(full_run))
    assert tables.run_dir == full_run and isinstance(tables.run_dir, Path)
    assert tables.missing == ()
    assert tables.manifest == MANIFEST and tables.summary == SUMMARY
    assert tables.config == MANIFEST["config"] and tables.n_legs == 2
    assert tables.status == "diverged"


@pytest.mark.parametrize("name", ["legs", "body", "events"])
def test_only_the_documented_columns_are_kept_in_their_order(full_run, name):
    """legs.parquet holds five more columns (commands, measured angle and length) that
    the analysis never reads: they are left out, so a 20 s run's tables stay small; the
    others have just the documented ones. Values exact."""
    frame = getattr(load_run(full_run), name)
    assert list(frame.columns) == list(TABLE_COLUMNS[name])
    for column in TABLE_COLUMNS[name]:
        assert frame[column].tolist() == ROWS[name][column], column


def test_terrain_events_keep_their_extra_columns_after_the_documented_ones(full_run):
    """terrain_events.parquet's ``top`` (where a piece came back) is not in the
    documented stand-in columns but is kept, after them: the terrain analysis reads it
    (the height a restored piece came back at)."""
    frame = load_run(full_run).terrain_events
    assert list(frame.columns) == [*TABLE_COLUMNS["terrain_events"], "top"]
    for column in frame.columns:
        assert frame[column].tolist() == ROWS["terrain_events"][column], column


@pytest.mark.parametrize(
    ("name", "columns"),
    [("body", ["point"]), ("events", ["rule"]), ("terrain_events", ["event", "piece"])],
)
def test_strings_are_read_as_categories(full_run, name, columns):
    """A 20 s run of 41 legs has ≈ 166 000 body rows (83 points × 2000 samples): its
    "T"/"C" column as categories (one byte a row) rather than Python strings (≈ 50
    bytes a row)."""
    frame = getattr(load_run(full_run), name)
    for column in columns:
        assert isinstance(frame[column].dtype, pd.CategoricalDtype), column
        assert sorted(frame[column].cat.categories) == sorted(set(ROWS[name][column]))


def test_a_file_without_some_columns_keeps_those_it_has(tmp_path):
    """A body file with only t, point, x, z (written in another order) reads as those
    four, in the documented order: a column is read only if the file has it."""
    run_dir = _write(tmp_path / "run", names=("legs", "events"))
    subset = {c: ROWS["body"][c] for c in ("z", "x", "point", "t")}
    schema = pa.schema([SCHEMAS["body"].field(c) for c in subset])
    pq.write_table(pa.Table.from_pydict(subset, schema=schema), run_dir / "body.parquet")
    tables = load_run(run_dir)
    assert list(tables.body.columns) == ["t", "point", "x", "z"]
    assert tables.body["x"].tolist() == ROWS["body"]["x"]
    assert tables.missing == ()  # terrain_events is optional
    assert tables.terrain_events.empty
