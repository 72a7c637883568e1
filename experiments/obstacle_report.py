"""The gait before, on and after each obstacle against flat ground (issue 12, item 4b),
from the terrain grids' recorded runs of the paper's law (``controller=reflex``).

    python -m experiments.obstacle_report [--results results/multirun] [--out docs]

reads the reflex runs of ``gap_study``, ``bump_study``, ``rough_study``,
``steps_windows`` and ``friction_study`` and, as flat ground, the runs of
``flat_windows`` with the same seeds (``--flat`` names another flat grid), and writes
``docs/obstacle_tables.md`` and ``docs/figures/obstacle_windows.png``. The windows, the
metrics and the test are those of `centipede.analysis.obstacle_windows`. A grid whose
summary.parquet is missing is skipped with a message.

p-values are adjusted by Holm within each family of one metric and one contrast across
the conditions (the question "does this obstacle change this metric" asked of every
obstacle at once); the table gives both.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from centipede.analysis.obstacle_windows import (  # noqa: E402
    CONTRASTS,
    WINDOW_METRICS,
    contrast_tests,
    gait_tracks,
    holm,
    lag_window_check,
    paired_windows,
)
from centipede.analysis.run_files import load_run  # noqa: E402
from experiments.study_report import report_parser  # noqa: E402


@dataclass(frozen=True)
class Condition:
    """One obstacle: its ``grid``, the swept ``column`` and its ``value`` (None: the
    grid has one condition), a ``label`` for the tables."""

    label: str
    grid: str
    column: str | None
    value: float | None


CONDITIONS = [
    *(Condition(f"gap {w:g} mm", "gap_study", "terrain.width", w * 1e-3) for w in (4, 8, 12, 16)),
    *(
        Condition(f"blocks {h:g} mm", "bump_study", "terrain.height", h * 1e-3)
        for h in (0.5, 1.0, 1.5)
    ),
    *(Condition(f"rough {h:g} mm", "rough_study", "terrain.height", h * 1e-3) for h in (0.5, 1.0)),
    Condition("steps 4 × 0.5 mm", "steps_windows", None, None),
    *(
        Condition(f"slippery μ = {m:g}", "friction_study", "terrain.friction", m)
        for m in (1.0, 0.6, 0.3, 0.1)
    ),
]
LABELS = {
    "wave_number_lags": "W (a, lags)",
    "wave_number_groups": "W (b, groups)",
    "foothold_spacing": "d (mm)",
    "support_legs": "support legs",
    "order_parameter": "R",
}
#: Metrics shown in the tables in other units than SI: spacing in mm.
SCALE = {"foothold_spacing": 1e3}


@functools.cache
def _summary(results: Path, grid: str) -> pd.DataFrame | None:
    path = results / grid / "summary.parquet"
    if not path.exists():
        print(f"skipped {grid}: no {path}")
        return None
    return pd.read_parquet(path)


def run_dirs(results: Path, grid: str, column: str | None, value: float | None) -> dict[int, Path]:
    """Run directories by seed of the ok reflex runs of one condition of a grid."""
    df = _summary(results, grid)
    if df is None:
        return {}
    keep = df["status"] == "ok"
    if "controller" in df.columns:
        keep &= df["controller"] == "reflex"
    if column is not None and value is not None:
        keep &= np.isclose(df[column].astype(float), value)
    seeds = df.loc[keep, "seed"].astype(int)
    if seeds.duplicated().any():
        raise ValueError(
            f"{grid}: seeds {sorted(set(seeds[seeds.duplicated()]))} have several runs in "
            f"one condition; the pairing by seed needs one"
        )
    return {int(r.seed): results / grid / r.job_dir for r in df[keep].itertuples()}


def condition_tables(results: Path, flat_grid: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Per seed and window (``per_seed``) and per metric and contrast (``tests``, with
    ``p_holm``) of every condition whose runs exist, each with a ``condition`` column."""
    flat = run_dirs(results, flat_grid, None, None)
    per_seed, tests = [], []
    for i, c in enumerate(CONDITIONS):
        runs = run_dirs(results, c.grid, c.column, c.value)
        if not runs or not flat:
            continue
        rows = paired_windows(runs, flat)
        if rows.empty:
            continue
        per_seed.append(rows.assign(condition=c.label))
        tests.append(contrast_tests(rows, seed=i).assign(condition=c.label))
    if not tests:
        return pd.DataFrame(), pd.DataFrame()
    table = pd.concat(tests, ignore_index=True)
    table["p_holm"] = np.nan
    for _, idx in table.groupby(["metric", "contrast"]).groups.items():
        table.loc[idx, "p_holm"] = holm(table.loc[idx, "p"].to_numpy(dtype=float))
    return pd.concat(per_seed, ignore_index=True), table


#: Window lengths (s) of the check of wave number (a) on flat ground, from one flat step
#: period (0.33 s) to six; windows every `LAG_CHECK_STEP` s from `LAG_CHECK_FROM` s.
LAG_CHECK_LENGTHS = (0.33, 0.5, 0.67, 1.0, 2.0)
LAG_CHECK_STEP = 0.1
LAG_CHECK_FROM = 1.0


def lag_check_table(flat: dict[int, Path]) -> str:
    """Wave number (a) on short windows of the flat runs, against each run's own
    last-half value: the share of windows where it is defined, the mean error and its
    spread (waves)."""
    parts = [
        lag_window_check(
            gait_tracks(load_run(d)), LAG_CHECK_LENGTHS, LAG_CHECK_STEP, LAG_CHECK_FROM
        )
        for d in flat.values()
    ]
    df = pd.concat(parts, ignore_index=True)
    lines = [
        f"### Wave number (a) on short windows of flat ground ({len(flat)} runs, windows "
        f"every {LAG_CHECK_STEP:g} s from {LAG_CHECK_FROM:g} s, error against the run's "
        "last half)\n",
        "| window (s) | windows | defined | mean error | s.d. | largest abs. error |",
        "|---|---|---|---|---|---|",
    ]
    for length, g in df.groupby("length"):
        e = g["error"].to_numpy(dtype=float)
        ok = np.isfinite(e)
        lines.append(
            f"| {length:g} | {len(g)} | {ok.mean():.1%} | {_fmt(e[ok].mean(), 2)} | "
            f"{_fmt(e[ok].std(ddof=1), 2)} | {_fmt(np.abs(e[ok]).max(), 2)} |"
        )
    return "\n".join(lines) + "\n"


def _fmt(v: float, digits: int = 3) -> str:
    return "—" if not np.isfinite(v) else f"{v:.{digits}g}"


def _p(v: float) -> str:
    return "—" if not np.isfinite(v) else (f"{v:.3f}" if v >= 0.001 else f"{v:.1e}")


def markdown(per_seed: pd.DataFrame, tests: pd.DataFrame) -> str:
    """The windows' lengths, then one table per contrast: per condition and metric the
    obstacle's and flat ground's mean contrast, the paired difference with its
    interval, p and Holm's p."""
    lines = ["### Windows (s, mean over seeds)\n"]
    lines += [
        "| condition | seeds | before | on | after | seeds with an after window |",
        "|---|---|---|---|---|---|",
    ]
    for cond, g in per_seed.groupby("condition", sort=False):
        length = g.pivot(index="seed", columns="window", values="length")
        lines.append(
            f"| {cond} | {length.shape[0]} | {_fmt(length['before'].mean())} | "
            f"{_fmt(length['on'].mean())} | {_fmt(length['after'].mean())} | "
            f"{int(length['after'].notna().sum())} |"
        )
    for contrast in CONTRASTS:
        lines += [
            f"\n### {contrast}: obstacle run, flat run at the same times, paired "
            f"difference D [95 % bootstrap], sign-flip p (Holm)\n",
            "| condition | metric | seeds | obstacle | flat | D | p | p (Holm) |",
            "|---|---|---|---|---|---|---|---|",
        ]
        part = tests[tests["contrast"] == contrast]
        for _, r in part.iterrows():
            k = SCALE.get(r["metric"], 1.0)
            undefined = f" ({int(r['undefined'])} undefined)" if r["undefined"] else ""
            lines.append(
                f"| {r['condition']} | {LABELS[r['metric']]} | {int(r['seeds'])}{undefined} | "
                f"{_fmt(k * r['obstacle'])} | {_fmt(k * r['flat'])} | "
                f"{_fmt(k * r['difference'])} [{_fmt(k * r['low'])}, {_fmt(k * r['high'])}] | "
                f"{_p(r['p'])} | {_p(r['p_holm'])} |"
            )
    return "\n".join(lines) + "\n"


def plot(tests: pd.DataFrame, path: Path) -> None:
    """The paired differences with their intervals, one panel per metric, the
    conditions along x, on − before and after − before side by side."""
    conditions = list(dict.fromkeys(tests["condition"]))
    fig = Figure(figsize=(3.2 * len(WINDOW_METRICS), 4.2))
    axes = fig.subplots(1, len(WINDOW_METRICS))
    x = np.arange(len(conditions))
    for ax, metric in zip(axes, WINDOW_METRICS, strict=True):
        k = SCALE.get(metric, 1.0)
        for j, (contrast, colour) in enumerate(zip(CONTRASTS, ("#d55e00", "#0072b2"), strict=True)):
            t = (
                tests[(tests["metric"] == metric) & (tests["contrast"] == contrast)]
                .set_index("condition")
                .reindex(conditions)
            )
            d = k * t["difference"].to_numpy(dtype=float)
            err = np.abs(k * t[["low", "high"]].to_numpy(dtype=float).T - d)
            ax.errorbar(
                x + 0.15 * (2 * j - 1),
                d,
                yerr=np.nan_to_num(err),
                fmt="o",
                ms=3,
                color=colour,
                label=contrast,
            )
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_xticks(x, conditions, rotation=70, fontsize=6)
        ax.set_title(f"D of {LABELS[metric]}", fontsize=8)
        ax.grid(alpha=0.3, axis="y")
    axes[0].legend(fontsize=7, frameon=False)
    fig.suptitle(
        "Obstacle minus flat ground at the same times (paired by seed), 95 % bootstrap", fontsize=9
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv: list[str] | None = None) -> None:
    ap = report_parser(__doc__.splitlines()[0])
    ap.add_argument("--flat", default="flat_windows", help="the flat grid (same seeds)")
    args = ap.parse_args(argv)
    per_seed, tests = condition_tables(args.results, args.flat)
    if tests.empty:
        print("no obstacle condition with runs: nothing written")
        return
    (args.out / "figures").mkdir(parents=True, exist_ok=True)
    text = (
        "# Before, on and after each obstacle (generated by "
        "`python -m experiments.obstacle_report`)\n\n"
        f"The paper's law (`controller=reflex`), flat ground from `{args.flat}` (same "
        "seeds); windows, metrics and test: `centipede/analysis/obstacle_windows.py`. "
        "W (a) is undefined in a window shorter than 0.67 s or where a neighbour pair "
        "has no step cycle; such seeds are left out and counted.\n\n"
    )
    flat = run_dirs(args.results, args.flat, None, None)
    tables = markdown(per_seed, tests) + "\n" + lag_check_table(flat)
    (args.out / "obstacle_tables.md").write_text(text + tables)
    plot(tests, args.out / "figures" / "obstacle_windows.png")
    print(
        f"wrote {args.out / 'obstacle_tables.md'} and {args.out / 'figures/obstacle_windows.png'}"
    )


if __name__ == "__main__":
    main()
