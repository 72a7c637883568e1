"""The run summary, computed from the recorded files alone.

Definitions (SI):

- ``sim_time``: time of the last recorded sample (s), the controller starting at t = 0;
- ``distance``: forward (+x) displacement of the centroid of the leg bases C_i from the
  first to the last sample (m);
- ``mean_speed``: distance / (t_last − t_first) (m/s);
- ``min_legs_in_contact`` / ``mean_legs_in_contact``: per sample, the number of legs
  with ``contact`` (N_i > N_contact); the minimum and the mean over samples;
- ``rule_counts``: how many times each transition rule fired.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pyarrow.parquet as pq

from centipede.controller import RULES


def summarize_files(run_dir: Path) -> dict[str, Any]:
    """Kinematic and contact statistics of a run directory's Parquet files."""
    legs = pq.read_table(run_dir / "legs.parquet", columns=["t", "contact"]).to_pandas()
    body = pq.read_table(run_dir / "body.parquet", columns=["t", "point", "x"]).to_pandas()
    events = pq.read_table(run_dir / "events.parquet", columns=["rule"]).to_pandas()
    out: dict[str, Any] = {"samples": int(legs["t"].nunique())}
    if legs.empty:
        out.update(sim_time=0.0, distance=None, mean_speed=None, min_legs_in_contact=None,
                   mean_legs_in_contact=None)
    else:
        in_contact = legs.groupby("t", sort=True)["contact"].sum()
        centroid = body[body["point"] == "C"].groupby("t", sort=True)["x"].mean()
        t0, t1 = float(centroid.index[0]), float(centroid.index[-1])
        distance = float(centroid.iloc[-1] - centroid.iloc[0])
        out.update(
            sim_time=t1,
            distance=distance,
            mean_speed=distance / (t1 - t0) if t1 > t0 else None,
            min_legs_in_contact=int(in_contact.min()),
            mean_legs_in_contact=float(in_contact.mean()),
        )
    counts = events["rule"].value_counts()
    out["rule_counts"] = {rule: int(counts.get(rule, 0)) for rule in RULES}
    return out

