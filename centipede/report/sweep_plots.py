"""The figures of a multirun report: statuses, each outcome metric per condition, and
an optimisation's history. Each is written as PNG (shown) and SVG (vector, linked).

Only jobs with status ``ok`` enter the metric plots. Numeric parameters are ordered
axes (means joined by lines); categorical ones (controller names, lists) are
categories side by side, never joined.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from centipede.analysis.definitions import METRICS, SUMMARY_KEYS
from centipede.report.conditions import (
    REPLICATE,
    is_outcome,
    numeric_axis,
    ordered_values,
    summarise,
    value_key,
)
from centipede.report.drawing import save_figure as save

STATUS_COLOURS = {
    "ok": "#2a7d2a",
    "diverged": "#c05a00",
    "error": "#b00020",
    "missing": "#e377c2",
    "running": "#888888",
    "interrupted": "#555555",
    "incomplete": "#8c564b",
    "corrupt": "#7f0000",
    "mixed": "#7f7f00",
    "invalid_config": "#7a3db8",
}


#: Units of the parameters people sweep (the config schemas say each field's unit).
PARAMETER_UNITS = {
    **{
        f"terrain.{k}": "m"
        for k in (
            "width",
            "start",
            "height",
            "height_min",
            "depth",
            "length",
            "spacing",
            "x_start",
            "x_end",
            "top",
        )
    },
    "controller.v_stance": "rad/s",
    "controller.v_swing": "rad/s",
    "controller.v_landing": "rad/s",
    "controller.beta": "m",
    "controller.l_bar": "m",
    "sim.duration": "s",
    "robot.leg_stiffness": "N/m",
}


def parameter_label(param: str) -> str:
    """The parameter with its unit, e.g. ``terrain.width (m)``."""
    unit = PARAMETER_UNITS.get(param)
    return f"{param} ({unit})" if unit else param


def metric_label(metric: str) -> str:
    """The metric with its unit, e.g. ``speed (m/s)``; yes/no outcomes as rates."""
    d = METRICS.get(metric) or SUMMARY_KEYS.get(metric)
    return metric + (f" ({d.unit})" if d and d.unit else "")


def plot_status(df: pd.DataFrame, params: list[str], path: Path) -> Path:
    """Job statuses counted per value of each swept parameter (or overall)."""
    groups: list[str | None] = [*params] or [None]
    fig = Figure(figsize=(max(4.0, 4.2 * len(groups)), 3.4))
    axes = np.atleast_1d(fig.subplots(1, len(groups)))
    statuses = sorted(df["status"].astype(str).unique())
    for ax, p in zip(axes, groups):
        col = df[p].map(value_key) if p else pd.Series("all jobs", index=df.index)
        order = [value_key(v) for v in ordered_values(df[p])] if p else ["all jobs"]
        counts = pd.crosstab(col, df["status"].astype(str)).reindex(
            index=order, columns=statuses, fill_value=0
        )
        bottom = np.zeros(len(counts))
        positions = np.arange(len(counts))
        for status in statuses:
            ax.bar(
                positions,
                counts[status],
                bottom=bottom,
                label=status,
                color=STATUS_COLOURS.get(status, "#333"),
            )
            bottom += counts[status].to_numpy()
        ax.set_xticks(positions, counts.index, rotation=30, ha="right", fontsize=8)
        ax.set_xlabel(parameter_label(p) if p else "")
        ax.set_ylabel("jobs")
    axes[0].legend(
        fontsize=7, ncol=len(statuses), loc="lower left", bbox_to_anchor=(0.0, 1.02), frameon=False
    )
    fig.tight_layout()
    return save(fig, path)


def _series(ok: pd.DataFrame, by: list[str]) -> list[tuple[str, pd.DataFrame]]:
    """(label, jobs) per combination of the ``by`` parameters' values."""
    if not by:
        return [("", ok)]
    labels = ok[by].apply(lambda r: ", ".join(f"{p}={value_key(r[p])}" for p in by), axis=1)
    return [(label, ok[labels == label]) for label in sorted(labels.unique())]


def plot_conditions(
    df: pd.DataFrame, x_param: str | None, by: list[str], metrics: list[str], path: Path
) -> Path:
    """Each metric per condition: ``x_param`` on the x axis (None: all jobs in one
    group), one series per combination of ``by``; per condition the mean with its 95 %
    t interval (numbers; from 0 for a metric that is never negative) or the success
    rate with its Wilson interval (yes/no), and every job as a faint dot."""
    ok = df[df["status"] == "ok"]
    cols = min(3, len(metrics))
    nrows = math.ceil(len(metrics) / cols)
    fig = Figure(figsize=(4.4 * cols, 3.2 * nrows + 0.9))
    axes = np.atleast_1d(fig.subplots(nrows, cols, squeeze=False)).ravel()
    values = ordered_values(df[x_param]) if x_param else ["all jobs"]
    numeric = bool(x_param) and numeric_axis(df[x_param])
    series = _series(ok, by)
    width = 0.7 / max(1, len(series))
    # Series side by side: categories by a fraction of a slot, numbers by a fraction of
    # the smallest step between values, so that intervals do not hide each other.
    step = float(np.min(np.diff(values))) if numeric and len(values) > 1 else 1.0
    for ax, metric in zip(axes, metrics):
        outcome = is_outcome(ok[metric])
        # a metric no job ever has below 0 (a time, a speed, a count) cannot have a mean
        # below 0: a t interval of two jobs that reaches below is drawn from 0
        recorded = pd.to_numeric(ok[metric].astype("float64"), errors="coerce")
        floor = 0.0 if (recorded.dropna() >= 0).all() else -np.inf
        for s, (label, part) in enumerate(series):
            xs, centres, lows, highs = [], [], [], []
            for i, v in enumerate(values):
                jobs = (
                    part if x_param is None else part[part[x_param].map(value_key) == value_key(v)]
                )
                if jobs.empty:
                    continue
                st = summarise(jobs[metric])
                offset = (s - (len(series) - 1) / 2) * width * step * (0.3 if numeric else 1)
                x = (float(v) if numeric else i) + offset
                xs.append(x)
                centres.append(st["centre"])
                lows.append(max(st["low"], floor))
                highs.append(st["high"])
                dots = pd.to_numeric(jobs[metric].astype("float64"), errors="coerce")
                jitter = (np.arange(len(dots)) - (len(dots) - 1) / 2) * width * step * 0.08
                ax.scatter(x + jitter, dots, s=14, alpha=0.5, color=f"C{s}", linewidths=0, zorder=3)
            c, lo, hi = (np.array(a, dtype=float) for a in (centres, lows, highs))
            err = np.vstack(
                [np.where(np.isfinite(lo), c - lo, 0.0), np.where(np.isfinite(hi), hi - c, 0.0)]
            ).clip(min=0.0)  # an interval a few ulp inside its centre is no error bar
            ax.errorbar(
                xs,
                c,
                yerr=err,
                color=f"C{s}",
                marker="o",
                markersize=4,
                capsize=3,
                linewidth=1.2 if numeric else 0,
                elinewidth=1.2,
                label=label or None,
            )
        ax.set_title(("rate of " if outcome else "") + metric_label(metric), fontsize=9)
        if outcome:
            ax.set_ylim(-0.05, 1.05)
        ax.set_xlabel(parameter_label(x_param) if x_param else "", fontsize=8)
        ax.set_xticks(
            [float(v) for v in values] if numeric else range(len(values)),
            [value_key(v) for v in values],
            rotation=20 if not numeric else 0,
            ha="right" if not numeric else "center",
            fontsize=8,
        )
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for ax in axes[len(metrics) :]:
        ax.set_visible(False)
    if len(series) > 1:
        fig.legend(
            *axes[0].get_legend_handles_labels(),
            loc="upper center",
            fontsize=7,
            ncol=min(5, len(series)),
            frameon=False,
            bbox_to_anchor=(0.5, 1.0),
        )
    fig.tight_layout(rect=(0, 0, 1, 0.93 if len(series) > 1 else 1))
    return save(fig, path)


def replicate_note(df: pd.DataFrame, conditions: list[str]) -> str:
    """How many jobs (seeds) each condition has, said in words for the caption."""
    ok = df[df["status"] == "ok"]
    if ok.empty:
        return "no job with status ok"
    sizes = (
        ok.groupby([ok[p].map(value_key) for p in conditions]).size()
        if conditions
        else pd.Series([len(ok)])
    )
    lo, hi = int(sizes.min()), int(sizes.max())
    n = f"{lo}" if lo == hi else f"{lo}–{hi}"
    if hi < 2:
        return "one job per condition: no interval"
    return (
        f"{n} jobs per condition ({REPLICATE}s); mean with 95 % t interval, yes/no "
        f"outcomes as rate with 95 % Wilson interval; dots: single jobs"
    )


def plot_optimisation(
    df: pd.DataFrame, objective: str, params: list[str], path: Path, maximise: bool
) -> Path:
    """An optimisation sweep's history (objective per trial and the best so far) and
    the objective against each searched parameter, coloured by trial."""
    ok = df[df["status"] == "ok"].sort_values("job")
    y = pd.to_numeric(ok[objective].astype("float64"), errors="coerce")
    fig = Figure(figsize=(4.2 * (1 + len(params)), 3.4))
    axes = np.atleast_1d(fig.subplots(1, 1 + len(params)))
    best = y.cummax() if maximise else y.cummin()
    axes[0].scatter(ok["job"], y, s=12, color="C0", label="trial")
    axes[0].step(ok["job"], best, where="post", color="C3", label="best so far")
    axes[0].set_xlabel("trial (job number)")
    axes[0].set_ylabel(metric_label(objective))
    axes[0].legend(fontsize=7)
    for ax, p in zip(axes[1:], params):
        points = ax.scatter(
            pd.to_numeric(ok[p], errors="coerce"), y, c=ok["job"], s=14, cmap="viridis"
        )
        ax.set_xlabel(parameter_label(p))
        ax.set_ylabel(metric_label(objective))
    if params:
        fig.colorbar(points, ax=axes[-1], label="trial")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=7)
    fig.tight_layout()
    return save(fig, path)


def plotted(df: pd.DataFrame, metrics: list[str]) -> list[str]:
    """The metrics some ``ok`` job has a value for."""
    ok = df[df["status"] == "ok"]
    return [
        m
        for m in metrics
        if m in ok
        and ok[m]
        .map(
            lambda v: (
                v is not None and v is not pd.NA and not (isinstance(v, float) and math.isnan(v))
            )
        )
        .any()
    ]


def x_axis(df: pd.DataFrame, conditions: list[str]) -> tuple[str | None, list[str]]:
    """The parameter on the x axis (the numeric condition with the most values, else
    the condition with the most values) and the others (one series each)."""
    if not conditions:
        return None, []
    ranked = sorted(
        conditions, key=lambda p: (not numeric_axis(df[p]), -len(ordered_values(df[p])))
    )
    return ranked[0], [p for p in conditions if p != ranked[0]]
