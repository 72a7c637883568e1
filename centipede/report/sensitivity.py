"""The report page of a design sweep: its sensitivity indices with their intervals.

Written into ``SWEEP/sensitivity/`` (``index.html``, ``indices.csv``, one figure per
index kind, PNG and SVG) by the grid's end-of-run aggregation when the sweep has a
design, or by ``centipede-sensitivity SWEEP``. Reads only the sweep's files
(`centipede.analysis.sensitivity`).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from centipede.analysis.definitions import METRICS  # noqa: E402
from centipede.analysis.sensitivity import Design, sensitivity  # noqa: E402
from centipede.report.html import (  # noqa: E402
    esc,
    figure,
    page,
    table,
    text_cell,
    value_cell,
    warnings_list,
)


def _unit(metric: str) -> str:
    if metric == "valid_fraction":
        return ""
    d = METRICS.get(metric)
    return d.unit if d is not None else "?"


def plot_indices(indices: pd.DataFrame, method: str, path: Path) -> Path:
    """One panel per metric: per parameter the index as a bar with its 95 % interval
    (Morris: μ*, σ as a dot; Sobol': S1 and ST side by side)."""
    metrics = list(dict.fromkeys(indices["metric"]))
    cols = 2
    rows = int(np.ceil(len(metrics) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(12, 2.6 + 2.4 * rows), squeeze=False)
    for ax, m in zip(axes.flat, metrics):
        d = indices[indices["metric"] == m]
        d = d.iloc[::-1]  # the first parameter on top
        y = np.arange(len(d))
        if method == "morris":
            ax.barh(
                y,
                d["mu_star"],
                xerr=d["mu_star_conf"],
                color="#4c72b0",
                capsize=3,
                label="μ* (95 % interval)",
            )
            ax.plot(d["sigma"], y, "o", color="#dd8452", label="σ")
            unit = _unit(m)
            ax.set_xlabel(f"elementary effect ({unit + ' ' if unit else ''}per range)")
        else:
            ax.barh(
                y + 0.2, d["S1"], 0.4, xerr=d["S1_conf"], color="#4c72b0", capsize=3, label="S1"
            )
            ax.barh(
                y - 0.2, d["ST"], 0.4, xerr=d["ST_conf"], color="#dd8452", capsize=3, label="ST"
            )
            ax.set_xlabel("Sobol' index (share of variance)")
        ax.set_yticks(y, [p.split(".", 1)[-1] for p in d["parameter"]])
        ax.set_title(m)
        ax.axvline(0.0, color="#888", lw=0.8)
        ax.grid(axis="x", alpha=0.3)
    for ax in list(axes.flat)[len(metrics) :]:
        ax.axis("off")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=3, frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.savefig(path, dpi=110)
    fig.savefig(path.with_suffix(".svg"))
    plt.close(fig)
    return path


def _rows(indices: pd.DataFrame, method: str) -> tuple[list[str], list[list[str]]]:
    """The indices table; Sobol' adds ST − S1, the share of the variance a parameter
    owes to its interactions with the others."""
    if method == "sobol":
        indices = indices.assign(**{"ST − S1": indices["ST"] - indices["S1"]})
    keys = (
        ["mu_star", "mu_star_conf", "mu", "sigma"]
        if method == "morris"
        else ["S1", "S1_conf", "ST", "ST_conf", "ST − S1"]
    )
    header = ["metric", "unit", "parameter", *keys]
    rows = [
        [text_cell(r["metric"]), text_cell(_unit(r["metric"])), text_cell(r["parameter"])]
        + [value_cell(r[k]) for k in keys]
        for r in indices.to_dict("records")
    ]
    return header, rows


def write_sensitivity_report(sweep_dir: Path, metrics: list[str] | None = None) -> Path:
    """Compute the indices of a design sweep and write its page; return index.html."""
    sweep_dir = Path(sweep_dir)
    design, means, indices, skipped = sensitivity(sweep_dir, metrics)
    out = sweep_dir / "sensitivity"
    out.mkdir(parents=True, exist_ok=True)
    indices.to_csv(out / "indices.csv", index=False)
    means.to_csv(out / "point_means.csv", index=False)
    fig = plot_indices(indices, design.method, out / "indices.png")
    header, rows = _rows(indices, design.method)
    body = f"""
<h1>Sensitivity: {esc(sweep_dir.resolve().name)}</h1>
<p>{esc(_describe(design, means))}</p>
{figure(fig.name, _caption(design))}
<p class="svg"><a href="indices.svg">SVG</a> · <a href="indices.csv">indices.csv</a> ·
<a href="point_means.csv">point_means.csv</a> (each point's metrics, its seeds
averaged) · <a href="../report/index.html">the grid's report</a></p>
<h2>Metrics left out</h2>
{warnings_list(list(skipped.values()))}
<h2>Parameters and ranges (SI)</h2>
{
        table(
            ["parameter", "low", "high"],
            [
                [text_cell(n), value_cell(lo), value_cell(hi)]
                for n, (lo, hi) in zip(design.names, design.problem["bounds"])
            ],
        )
    }
<h2>Indices</h2>
<div class="scroll">{table(header, rows)}</div>
"""
    path = out / "index.html"
    path.write_text(page(f"Sensitivity {sweep_dir.name}", body))
    return path


def _describe(design: Design, means: pd.DataFrame) -> str:
    s = design.settings
    size = (
        f"{s['trajectories']} trajectories × {len(design.names) + 1} points, "
        f"{s.get('levels', 4)} levels"
        if design.method == "morris"
        else f"Saltelli design of {s['samples']} base samples × {len(design.names) + 2}"
    )
    jobs = int(means["jobs"].sum())
    empty = int((means["jobs"] == 0).sum())
    return (
        f"{'Morris screening' if design.method == 'morris' else 'Sobol indices'} (SALib) of "
        f"{len(design.names)} parameters: {size} = {len(design.points)} points (design seed "
        f"{s.get('seed', 0)}); {jobs} jobs with a result, "
        f"{means['jobs'].max() if len(means) else 0} per point at most; {empty} points "
        f"without any."
    )


def _caption(design: Design) -> str:
    if design.method == "morris":
        return (
            "Morris μ* (bars: mean absolute elementary effect, in the metric's unit per "
            "parameter range; whiskers: 95 % bootstrap interval over trajectories) and σ "
            "(dots: their spread; σ ≳ μ* means interactions or a non-linear effect). "
            "Parameters with μ* near zero do not set that metric."
        )
    return (
        "Sobol' first-order (S1) and total (ST) indices with 95 % bootstrap intervals: "
        "the share of the metric's variance over the ranges due to each parameter alone, "
        "and with all its interactions (ST − S1 in the table: the interactions' share)."
    )
