"""Global sensitivity indices of a design sweep (`centipede.design`), from its files.

Reads what the sweep wrote — ``design.json`` (the problem and the method),
``design.parquet`` (the points) and ``summary.parquet`` (one row per job) — and gives,
per metric and parameter, the indices of SALib's estimators (no estimator of our own):

- Morris (elementary effects): μ* (mean |EE|, the screening measure), its 95 %
  bootstrap interval half-width, μ (signed mean: the direction) and σ (spread of EE:
  interaction or non-linearity). Elementary effects are in the metric's unit per unit
  of the parameter *scaled to its range* (SALib's convention), so parameters of
  different units compare: μ* is the typical change of the metric when the parameter
  moves by the step Δ of the design, as a fraction of its range, divided by Δ.
- Sobol' (Saltelli design, first order and total): S1 and ST with 95 % intervals.

A point's jobs (its seeds) are averaged first; a point without a run that ended "ok"
(with the metric defined) has none, and ``valid_fraction`` (the share of its jobs that
ended "ok") says where the design left the model's valid region. Morris drops every
trajectory holding such a point (its effects are differences along it); Sobol' needs
every point and refuses.
Both say how many points were dropped; the bootstrap is seeded by the design's seed.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

#: The gait metrics a sensitivity study reports by default (summary.json keys).
DEFAULT_METRICS = (
    "valid_fraction",
    "wave_number_lags",
    "foothold_spacing_mean",
    "stride_length",
    "duty_factor",
    "speed",
    "speed_body_lengths_per_cycle",
    "step_period",
    "support_legs_mean",
    "order_parameter_mean",
)
#: Job statuses whose metrics count: "ok" only. A diverged run stopped early (its
#: metrics, if any, describe a few seconds); the share of a point's jobs that ended
#: "ok" is a metric of its own, `VALID`, so where the model stops being physics is a
#: result of the design too.
RESULTS = ("ok",)
#: Pseudo-metric: the fraction of a point's jobs that ended "ok".
VALID = "valid_fraction"


@dataclass(frozen=True)
class Design:
    """A design sweep as recorded: its section, SALib problem and points (SI)."""

    settings: dict[str, Any]
    problem: dict[str, Any]
    points: pd.DataFrame

    @property
    def method(self) -> str:
        return str(self.settings["method"])

    @property
    def names(self) -> list[str]:
        return list(self.problem["names"])


def load_design(sweep_dir: Path) -> Design:
    """The design of a sweep directory (FileNotFoundError if it has none)."""
    sweep_dir = Path(sweep_dir)
    meta = json.loads((sweep_dir / "design.json").read_text())
    points = pd.read_parquet(sweep_dir / "design.parquet")
    return Design(settings=meta["design"], problem=meta["problem"], points=points)


def point_means(design: Design, summary: pd.DataFrame, metrics: list[str]) -> pd.DataFrame:
    """Per point: ``jobs`` (with a result) and the mean of each metric over them.

    Job j runs point j // r, r = jobs / points (`centipede.design.design_jobs`: points
    outermost); each job's recorded parameter values are checked against its point's
    (Morris trajectories may visit one point twice, so values alone cannot name it)."""
    missing = [n for n in design.names if n not in summary.columns]
    if missing:
        raise ValueError(f"summary.parquet has no column for design parameters {missing}")
    n_points = len(design.points)
    if len(summary) % n_points:
        raise ValueError(
            f"{len(summary)} jobs for {n_points} design points: not a whole number per point"
        )
    jobs = summary.sort_values("job").reset_index(drop=True)
    point = jobs["job"].to_numpy() // (len(jobs) // n_points)
    recorded = jobs[design.names].to_numpy(dtype=float)
    expected = design.points[design.names].to_numpy(dtype=float)[point]
    known = np.isfinite(recorded).all(axis=1)  # a missing job's row may lack them
    wrong = known & ~np.all(np.isclose(recorded, expected, rtol=1e-12, atol=0.0), axis=1)
    if wrong.any():
        j = int(jobs["job"].iloc[int(np.flatnonzero(wrong)[0])])
        raise ValueError(f"job {j}'s parameters are not those of design point {point[j]}")
    ok = jobs["status"].isin(RESULTS).to_numpy()
    out = pd.DataFrame({"point": design.points["point"]})
    out["jobs"] = np.bincount(point[ok], minlength=n_points)
    finished = ~jobs["status"].isin(("missing", "running")).to_numpy()
    for m in metrics:
        if m == VALID:
            share = pd.Series(ok.astype(float)).where(finished)
            out[m] = share.groupby(point).mean().reindex(range(n_points)).to_numpy()
            continue
        values = pd.to_numeric(jobs[m], errors="coerce").where(ok)
        out[m] = values.groupby(point).mean().reindex(range(n_points)).to_numpy()
    return out


def _per_parameter(
    metric: str, names: list[str], res: Any, keys: tuple[str, ...], **extra: int
) -> list[dict[str, Any]]:
    """One row per parameter of SALib's result ``res``: its ``keys``, and ``extra``."""
    return [
        {"metric": metric, "parameter": name, **{k: float(res[k][i]) for k in keys}, **extra}
        for i, name in enumerate(names)
    ]


def morris_indices(design: Design, means: pd.DataFrame, metrics: list[str]) -> pd.DataFrame:
    """Morris μ*, its 95 % interval half-width, μ and σ per (metric, parameter)."""
    from SALib.analyze import morris

    k = len(design.names)
    x = design.points[design.names].to_numpy(dtype=float)
    seed = int(design.settings.get("seed", 0))
    out = []
    for m in metrics:
        y = means[m].to_numpy(dtype=float)
        per_traj = y.reshape(-1, k + 1)
        keep = np.isfinite(per_traj).all(axis=1)
        if keep.sum() < 2:
            raise ValueError(f"{m}: fewer than 2 complete trajectories ({int(keep.sum())})")
        rows = np.repeat(keep, k + 1)
        res = morris.analyze(
            design.problem,
            x[rows],
            y[rows],
            num_levels=int(design.settings.get("levels", 4)),
            conf_level=0.95,
            num_resamples=1000,
            print_to_console=False,
            seed=seed,
        )
        out += _per_parameter(
            m,
            design.names,
            res,
            ("mu_star", "mu_star_conf", "mu", "sigma"),
            trajectories=int(keep.sum()),
            trajectories_dropped=int((~keep).sum()),
        )
    return pd.DataFrame(out)


def sobol_indices(
    design: Design, means: pd.DataFrame, metrics: list[str], base_samples: int | None = None
) -> pd.DataFrame:
    """Sobol' S1 and ST with their 95 % interval half-widths per (metric, parameter).

    ``base_samples``: the indices of the design's first n base samples only (its first
    n·(k + 2) points), a power of two ≤ the design's: the scrambled Sobol' sequence is
    nested, so these are the indices the design of n samples would give — the check of
    whether the design's N was enough (`centipede.design.sample`)."""
    from SALib.analyze import sobol

    seed = int(design.settings.get("seed", 0))
    n_full = int(design.settings["samples"])
    n = n_full if base_samples is None else int(base_samples)
    if n < 2 or n & (n - 1) or n > n_full:
        raise ValueError(f"base_samples = {n}: a power of two in [2, {n_full}]")
    rows = n * (len(design.names) + 2)
    out = []
    for m in metrics:
        y = means[m].to_numpy(dtype=float)[:rows]
        if not np.isfinite(y).all():
            raise ValueError(
                f"{m}: {int((~np.isfinite(y)).sum())} of {y.size} points have no value; "
                f"Sobol' indices need every point (resume the sweep, or drop the metric)"
            )
        if np.ptp(y) == 0.0:
            raise ValueError(f"{m}: {y[0]:g} at every point, no variance to apportion")
        res = sobol.analyze(
            design.problem,
            y,
            calc_second_order=False,
            conf_level=0.95,
            num_resamples=1000,
            print_to_console=False,
            # SALib's Sobol' analysis seeds its bootstrap only `if seed:` — a design
            # seed of 0 would draw from numpy's global state and the intervals would
            # change from call to call; seed + 1 is never 0
            seed=seed + 1,
        )
        out += _per_parameter(
            m, design.names, res, ("S1", "S1_conf", "ST", "ST_conf"), base_samples=n
        )
    return pd.DataFrame(out)


def sensitivity(
    sweep_dir: Path, metrics: list[str] | None = None
) -> tuple[Design, pd.DataFrame, pd.DataFrame, dict[str, str]]:
    """The design, the point means, the indices of a finished design sweep, and the
    metrics left out with the reason (too few complete trajectories, holes for Sobol')."""
    design = load_design(sweep_dir)
    # the grid's table as written (typed by `centipede.data.typed_summary`); read here
    # directly so that analysis does not depend on the data API above it
    summary = pd.read_parquet(Path(sweep_dir) / "summary.parquet")
    chosen = [m for m in (metrics or DEFAULT_METRICS) if m in summary.columns or m == VALID]
    if not chosen:
        raise ValueError(f"none of the metrics {metrics or DEFAULT_METRICS} is in the summary")
    means = point_means(design, summary, chosen)
    analyse = morris_indices if design.method == "morris" else sobol_indices
    tables, skipped = [], {}
    for m in chosen:
        try:
            tables.append(analyse(design, means, [m]))
        except ValueError as exc:
            skipped[m] = str(exc)
    if not tables:
        raise ValueError("no metric has indices: " + "; ".join(skipped.values()))
    return design, means, pd.concat(tables, ignore_index=True), skipped
