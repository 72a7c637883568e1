"""Figures and tables of the terrain study, from the grids' summary.parquet files.

    python -m experiments.run -m +experiment=gap_study        # (and bump_, rough_,
    python -m experiments.run -m +experiment=bump_study       #  scaffold_study,
    ...                                                       #  reproduce_flat)
    python -m experiments.study_report [--results results/multirun] [--out docs]

writes ``docs/figures/study_*.png`` and ``docs/study_tables.md`` (the numbers quoted in
docs/study.md). A study whose summary.parquet is missing is skipped with a message.

Statistics over seeds (`centipede.analysis.statistics`): rates (k/n) with their 95 %
Wilson interval and the two-sided Fisher exact test of each ablation against the full
law (``reflex``) at the same condition; metric means with their 95 % percentile-bootstrap
interval over seeds (seeded by the row's index, so the tables are reproducible). A rate
whose value is undefined in a run (``crossing_success`` not judged) counts as not
achieved.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import math  # noqa: E402

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from centipede.analysis.statistics import bootstrap_interval, fisher_exact, wilson  # noqa: E402

CONTROLLERS = ["reflex", "no_wait", "no_following", "no_contact_rules", "baseline"]
COLOURS = {
    "reflex": "#000000",
    "no_wait": "#e69f00",
    "no_following": "#56b4e9",
    "no_contact_rules": "#d55e00",
    "baseline": "#009e73",
}


def _load(results: Path, study: str) -> pd.DataFrame | None:
    path = results / study / "summary.parquet"
    if not path.exists():
        print(f"skipped {study}: no {path}")
        return None
    return pd.read_parquet(path)


#: Rates of the crossing studies: (column, label); a rate is a share of runs.
CROSSING_RATES = {
    "crossing_success": "success",
    "crossed": "crossed",
    "body_touched_ground": "body on the ground",
    "diverged": "diverged",
}
#: Metrics of the crossing studies: (column, label, factor to the unit shown).
CROSSING_METRICS = {
    "time_to_cross": ("time to cross (s)", 1.0),
    "speed": ("speed (mm/s)", 1e3),
}


def _rate(df: pd.DataFrame, column: str) -> tuple[int, int]:
    """Runs where ``column`` is true (a null counts as false), and runs."""
    return int(df[column].astype("boolean").fillna(False).sum()), len(df)


def condition_rows(
    df: pd.DataFrame, by: str, rates: dict[str, str], metrics: dict[str, tuple[str, float]]
) -> pd.DataFrame:
    """Per (controller, ``by``): seeds; each rate's k, n, Wilson interval and Fisher p
    against ``reflex`` at the same ``by``; each metric's mean and bootstrap interval
    over seeds; the fewest support legs over the seeds (where recorded)."""
    rows = []
    keys = sorted(df.groupby(["controller", by]).groups, key=lambda k: (str(k[1]), k[0]))
    for i, (controller, level) in enumerate(keys):
        g = df[(df["controller"] == controller) & (df[by] == level)]
        ref = df[(df["controller"] == "reflex") & (df[by] == level)]
        row: dict[str, object] = {"controller": controller, by: level, "seeds": g["seed"].nunique()}
        for column in rates:
            k, n = _rate(g, column)
            k_ref, n_ref = _rate(ref, column)
            lo, hi = wilson(k, n)
            p = fisher_exact(k, n, k_ref, n_ref) if controller != "reflex" else math.nan
            row.update({f"{column}_k": k, f"{column}_n": n, f"{column}_lo": lo})
            row.update({f"{column}_hi": hi, f"{column}_p": p})
        for column, (_, factor) in metrics.items():
            v = pd.to_numeric(g[column], errors="coerce").to_numpy(dtype=float) * factor
            mean, lo, hi = bootstrap_interval(v, seed=i)
            row.update({column: mean, f"{column}_lo": lo, f"{column}_hi": hi})
        if "support_legs_min_crossing" in g:
            fewest = pd.to_numeric(g["support_legs_min_crossing"], errors="coerce").min()
            row["support_legs_min_crossing"] = fewest
        if "crossing_validity_failures" in g:
            row["invalid_crossings"] = invalid_crossings(g)
        rows.append(row)
    return pd.DataFrame(rows)


def invalid_crossings(g: pd.DataFrame) -> str:
    """Why the runs that crossed without the body touching the ground failed the
    validity criteria: each criterion with its number of runs ("" if none failed)."""
    crossed = g["crossed"].astype("boolean").fillna(False)
    touched = g["body_touched_ground"].astype("boolean").fillna(False)
    failures = g.loc[crossed & ~touched, "crossing_validity_failures"].dropna().astype(str)
    counts = pd.Series([f for text in failures for f in text.split(",") if f.strip()])
    counts = counts.str.strip().value_counts()
    return ", ".join(f"{name} {n}" for name, n in counts.items())


def _num(v: float | None, digits: int = 3) -> str:
    return "—" if v is None or not np.isfinite(v) else f"{float(v):.{digits}g}"


def _p(v: float) -> str:
    return "" if not np.isfinite(v) else (f", p = {v:.2g}" if v >= 0.001 else f", p = {v:.0e}")


def rate_cell(r: pd.Series, column: str) -> str:
    """k/n [Wilson 95 %], and Fisher's p against reflex."""
    k, n = int(r[f"{column}_k"]), int(r[f"{column}_n"])
    return f"{k}/{n} [{r[f'{column}_lo']:.2f}, {r[f'{column}_hi']:.2f}]{_p(r[f'{column}_p'])}"


def metric_cell(r: pd.Series, column: str) -> str:
    """mean [bootstrap 95 %]."""
    return f"{_num(r[column])} [{_num(r[f'{column}_lo'])}, {_num(r[f'{column}_hi'])}]"


def _markdown(
    table: pd.DataFrame, by: str, rates: dict[str, str], metrics: dict[str, tuple[str, float]]
) -> str:
    shown = [rates[c] for c in rates] + [label for label, _ in metrics.values()]
    fewest = "support_legs_min_crossing" in table
    why = "invalid_crossings" in table
    head = [by, "controller", "seeds", *shown] + (["min. support legs"] if fewest else [])
    head += ["crossed, body up, invalid: why (runs)"] if why else []
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    order = {c: i for i, c in enumerate(CONTROLLERS)}
    table = table.sort_values(
        [by, "controller"], key=lambda s: s.map(order) if s.name == "controller" else s
    )
    for _, r in table.iterrows():
        cells = [f"{r[by]:g}" if isinstance(r[by], float) else str(r[by]), r["controller"]]
        cells.append(str(int(r["seeds"])))
        cells += [rate_cell(r, c) for c in rates] + [metric_cell(r, c) for c in metrics]
        if fewest:
            cells.append(_num(r["support_legs_min_crossing"]))
        if why:
            cells.append(str(r["invalid_crossings"]))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _plot(table: pd.DataFrame, x: str, xlabel: str, title: str, path: Path) -> None:
    """Success rate (Wilson bars), time to cross and speed (bootstrap bars) against x."""
    panels = [("crossing_success", "success rate", True)] + [
        (c, label, False) for c, (label, _) in CROSSING_METRICS.items()
    ]
    fig = Figure(figsize=(4.0 * len(panels), 3.3))
    axes = fig.subplots(1, len(panels))
    for ax, (column, label, is_rate) in zip(axes, panels, strict=True):
        for j, c in enumerate(CONTROLLERS):
            rows = table[table["controller"] == c].sort_values(x)
            if not len(rows):
                continue
            y = rows[f"{column}_k"] / rows[f"{column}_n"] if is_rate else rows[column]
            lo, hi = rows[f"{column}_lo"], rows[f"{column}_hi"]
            err = np.nan_to_num(np.abs(np.vstack([lo, hi]) - y.to_numpy(dtype=float)))
            dx = (j - 2) * 0.02 * (table[x].max() - table[x].min() or 1.0)
            ax.errorbar(
                rows[x] + dx, y, yerr=err, fmt="o-", color=COLOURS[c], label=c, lw=1.2, ms=3
            )
        ax.set_xlabel(xlabel)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, frameon=False)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def crossing_study(df: pd.DataFrame, x: str, xlabel: str, name: str, title: str, out: Path) -> str:
    """The crossing table and figure of one grid; ``diverged``: the run stopped on a
    numerical failure (`centipede.divergence`; its metrics cover what it recorded)."""
    df = df.assign(diverged=df["status"] == "diverged")
    table = condition_rows(df, x, CROSSING_RATES, CROSSING_METRICS)
    _plot(table, x, xlabel, title, out / "figures" / f"study_{name}.png")
    return f"### {title}\n\n{_markdown(table, x, CROSSING_RATES, CROSSING_METRICS)}\n"


SCAFFOLD_RATES = {"body_touched_ground": "body on the ground", "physically_valid": "valid run"}
SCAFFOLD_METRICS = {
    "speed": ("speed (mm/s)", 1e3),
    "rule_counts.B1": ("B1 count", 1.0),
    "rule_counts.B2": ("B2 count", 1.0),
    "rule_counts.C3": ("C3 count", 1.0),
}


def scaffold_study(df: pd.DataFrame, out: Path) -> str:
    df = df.assign(scenario=df["terrain"])
    table = condition_rows(df, "scenario", SCAFFOLD_RATES, SCAFFOLD_METRICS)
    fig = Figure(figsize=(12, 3.3))
    axes = fig.subplots(1, 3)
    scenarios = sorted(table["scenario"].unique())
    for ax, (column, label, is_rate) in zip(
        axes,
        [
            ("speed", "speed (mm/s)", False),
            ("body_touched_ground", "runs with the body on the ground", True),
            ("rule_counts.B2", "B2 count", False),
        ],
        strict=True,
    ):
        for k, scenario in enumerate(scenarios):
            t = table[table["scenario"] == scenario].set_index("controller").reindex(CONTROLLERS)
            y = (t[f"{column}_k"] / t[f"{column}_n"] if is_rate else t[column]).to_numpy(
                dtype=float
            )
            err = np.nan_to_num(np.abs(np.vstack([t[f"{column}_lo"], t[f"{column}_hi"]]) - y))
            ax.bar(
                np.arange(len(CONTROLLERS)) + 0.38 * k,
                y,
                width=0.38,
                label=scenario,
                yerr=err,
                capsize=2,
            )
        ax.set_xticks(np.arange(len(CONTROLLERS)) + 0.19, CONTROLLERS, rotation=25, fontsize=7)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, axis="y")
    axes[0].legend(fontsize=7, frameon=False)
    fig.suptitle("Disappearing and appearing scaffold, 20 legs (95 % intervals)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "figures" / "study_scaffold.png", dpi=110)
    return (
        "### Scaffold\n\n" + _markdown(table, "scenario", SCAFFOLD_RATES, SCAFFOLD_METRICS) + "\n"
    )


FLAT_METRICS = {
    "wave_number_lags": ("wave number (a)", 1.0),
    "wave_number_groups": ("wave number (b)", 1.0),
    "foothold_spacing_mean": ("foothold spacing (mm)", 1e3),
    "support_legs_mean": ("support legs", 1.0),
    "speed": ("speed (mm/s)", 1e3),
    "step_period": ("step period (s)", 1.0),
    "order_parameter_mean": ("order parameter R", 1.0),
    "convergence_time": ("convergence time (s)", 1.0),
}


def flat_study(df: pd.DataFrame) -> str:
    """Mean [bootstrap 95 %], s.d., min and max over the ok runs; the converged and
    physically valid runs as k/n [Wilson 95 %]."""
    ok = df[df["status"] == "ok"]
    lines = ["| metric | mean [95 %] | sd | min | max |", "|---|---|---|---|---|"]
    for i, (key, (label, factor)) in enumerate(FLAT_METRICS.items()):
        v = pd.to_numeric(ok[key], errors="coerce").to_numpy(dtype=float) * factor
        mean, lo, hi = bootstrap_interval(v, seed=i)
        lines.append(
            f"| {label} | {_num(mean, 4)} [{_num(lo, 4)}, {_num(hi, 4)}] | "
            f"{_num(np.nanstd(v, ddof=1), 2)} | {_num(np.nanmin(v), 4)} | {_num(np.nanmax(v), 4)} |"
        )
    rates = []
    for column in ("converged", "physically_valid"):
        k, n = _rate(ok, column)
        low, high = wilson(k, n)
        rates.append(f"{column}: {k}/{n} [{low:.2f}, {high:.2f}]")
    return (
        f"### Flat ground (reproduce_flat: {len(ok)} of {len(df)} runs ok; "
        f"{'; '.join(rates)})\n\n" + "\n".join(lines) + "\n"
    )


def report_parser(description: str) -> argparse.ArgumentParser:
    """``--results`` (where the grids are: $CENTIPEDE_RESULTS/multirun, as the grids'
    ``hydra.sweep.dir`` says) and ``--out`` (the docs folder)."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument(
        "--results",
        type=Path,
        default=Path(os.environ.get("CENTIPEDE_RESULTS", "results")) / "multirun",
        help="the grids' parent directory (default: $CENTIPEDE_RESULTS/multirun, as the grids)",
    )
    ap.add_argument("--out", type=Path, default=Path("docs"))
    return ap


def main(argv: list[str] | None = None) -> None:
    args = report_parser(__doc__.splitlines()[0]).parse_args(argv)
    (args.out / "figures").mkdir(parents=True, exist_ok=True)
    parts = [
        "# Study tables (generated by `python -m experiments.study_report`)\n",
        "Rates k/n [Wilson 95 %], p: Fisher's exact test against `reflex` at the same "
        "condition; means over seeds [percentile bootstrap 95 %]. Success = crossed, "
        "without the body touching the ground, physically valid (`crossing_success`, "
        "docs/analysis.md); crossed = the whole body beyond the obstacle at the end; "
        "time to cross over the runs that crossed; speed over the analysis window (the "
        "last half of each run); min. support legs = the fewest, over all seeds, while "
        "the body is over the obstacle.\n",
    ]
    gap = _load(args.results, "gap_study")
    if gap is not None:
        gap["gap_mm"] = gap["terrain.width"].astype(float) * 1e3
        parts.append(
            crossing_study(
                gap, "gap_mm", "gap width (mm)", "gaps", "Gaps, 20 legs (body 80 mm)", args.out
            )
        )
    bump = _load(args.results, "bump_study")
    if bump is not None:
        bump["height_mm"] = bump["terrain.height"].astype(float) * 1e3
        parts.append(
            crossing_study(
                bump,
                "height_mm",
                "block height (mm)",
                "bumps",
                "Three blocks, 20 legs (leg 8 mm)",
                args.out,
            )
        )
    rough = _load(args.results, "rough_study")
    if rough is not None:
        rough["roughness_mm"] = rough["terrain.height"].astype(float) * 1e3
        parts.append(
            crossing_study(
                rough,
                "roughness_mm",
                "largest block height (mm)",
                "rough",
                "Rough ground, 20 legs",
                args.out,
            )
        )
    scaffold = _load(args.results, "scaffold_study")
    if scaffold is not None:
        parts.append(scaffold_study(scaffold, args.out))
    flat = _load(args.results, "reproduce_flat")
    if flat is not None:
        parts.append(flat_study(flat))
    (args.out / "study_tables.md").write_text("\n".join(parts))
    print(f"wrote {args.out / 'study_tables.md'} and {args.out / 'figures'}")


if __name__ == "__main__":
    main()
