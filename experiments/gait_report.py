"""Figures and tables of the gait study (issue 12) and the perturbation studies (issue 13),
from the grids' files.

    centipede-run -m +experiment=sensitivity_morris          # what sets the gait
    centipede-run -m +experiment=speed_study                  # W against speed
    centipede-run -m +experiment=lost_legs_study engine=mujoco
    centipede-run -m +experiment=lost_legs_gap_study
    centipede-run -m +experiment=body_stiffness_study
    centipede-run -m +experiment=slope_study engine=mujoco
    centipede-run -m +experiment=friction_study engine=mujoco
    centipede-run -m +experiment=sensitivity_sobol            # the top four, quantified
    centipede-run -m +experiment=n_legs_study                 # body-length scaling
    centipede-run -m +experiment=animal_search                # the animal search, then
    centipede-run -m engine=mujoco sim.duration=10 <its best_params> 'seed=range(0,10)' \
        hydra.sweep.dir=results/multirun/animal_best          # its best point over seeds
    python -m experiments.gait_report [--results results/multirun] [--out docs]

writes ``docs/figures/gait_*.png`` and ``docs/gait_tables.md`` (every number quoted in
docs/gait.md and the perturbation section of docs/study.md). A study whose
summary.parquet is missing is skipped, saying so.

Statistics (`centipede.analysis.statistics`): a metric per condition is its mean over
seeds with a 95 % percentile-bootstrap interval (seeded by the condition's index); a
rate (crossing, a valid run) its Wilson 95 % interval; a condition against the
study's reference, Fisher's exact test for rates and the two-sided Mann–Whitney U test
for metrics (no normality assumed over 10 seeds; exact without ties); a trend over an
ordered factor, Spearman's ρ over every run with its p-value; a scaling, the exponent
of a power law fitted on log–log over every run, with its bootstrap interval.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass, replace
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from scipy import stats  # noqa: E402

from centipede.analysis.statistics import (  # noqa: E402
    bootstrap_interval,
    fisher_exact,
    power_law_exponent,
    wilson,
)

#: Metrics and their display (label, factor to the shown unit).
SHOWN = {
    "wave_number_lags": ("wave number W (lags)", 1.0),
    "foothold_spacing_mean": ("foothold spacing d (mm)", 1e3),
    "stride_length": ("stride (mm)", 1e3),
    "step_period": ("step period (s)", 1.0),
    "duty_factor": ("duty factor", 1.0),
    "speed": ("speed (mm/s)", 1e3),
    "speed_body_lengths_per_cycle": ("speed (body lengths / cycle)", 1.0),
    "support_legs_min": ("fewest legs in support", 1.0),
    "touchdowns_on_front_foothold": ("touchdowns on the front foothold", 1.0),
    "order_parameter_mean": ("order parameter", 1.0),
    "wave_spacing_ratio": ("W·d/L", 1.0),
    "animal_distance": ("distance to the animal", 1.0),
    "time_to_cross": ("time to cross (s)", 1.0),
    "support_legs_min_crossing": ("fewest legs in support while crossing", 1.0),
}


@dataclass(frozen=True)
class Study:
    """One declared grid: its factor (a summary column), the reference level, the
    metrics and rates it reports."""

    name: str
    factor: str
    reference: object
    metrics: tuple[str, ...]
    rates: tuple[str, ...] = ()
    title: str = ""


STUDIES = (
    Study(
        "speed_study",
        "controller.v_stance",
        5.0,
        (
            "wave_number_lags",
            "foothold_spacing_mean",
            "stride_length",
            "step_period",
            "duty_factor",
            "speed",
            "speed_body_lengths_per_cycle",
            "order_parameter_mean",
        ),
        ("ok", "converged", "physically_valid"),
        "Stroke speed V_stance = V_swing (rad/s)",
    ),
    Study(
        "lost_legs_study",
        "robot.lost_legs",
        "[]",
        (
            "speed",
            "wave_number_lags",
            "duty_factor",
            "support_legs_min",
            "touchdowns_on_front_foothold",
            "order_parameter_mean",
        ),
        ("ok", "converged", "physically_valid"),
        "Legs lost from the start (1 = head)",
    ),
    Study(
        "lost_legs_gap_study",
        "robot.lost_legs",
        "[]",
        ("time_to_cross", "support_legs_min_crossing"),
        ("crossing_success", "crossing_physically_valid", "body_touched_ground"),
        "Legs lost from the start, across an 8 mm gap",
    ),
    Study(
        "body_stiffness_study",
        "robot.body_stiffness",
        1.0e-3,
        ("speed", "support_legs_min"),
        ("crossing_success", "crossing_physically_valid", "body_touched_ground"),
        "Pitch stiffness (N·m/rad) on 1 mm rough ground",
    ),
    Study(
        "slope_study",
        "terrain.slope",
        0.0,
        ("speed", "wave_number_lags", "duty_factor", "support_legs_min"),
        ("ok", "physically_valid", "body_touched_ground"),
        "Slope (rad, + uphill)",
    ),
    Study(
        "n_legs_study",
        "robot.n_legs",
        20,
        (
            "wave_number_lags",
            "foothold_spacing_mean",
            "wave_spacing_ratio",
            "speed_body_lengths_per_cycle",
            "duty_factor",
            "order_parameter_mean",
        ),
        ("ok", "converged", "physically_valid"),
        "Number of legs N on flat ground",
    ),
    Study(
        "friction_study",
        "terrain.friction",
        1.0,
        ("speed", "support_legs_min"),
        ("crossing_success", "crossing_physically_valid", "body_touched_ground"),
        "Friction coefficient of a 40 mm patch",
    ),
)


def _level(value: object) -> object:
    """A factor's level as a hashable, sortable key (lists as their text)."""
    if isinstance(value, list | tuple | np.ndarray):
        return "[" + ",".join(str(int(v)) for v in value) + "]"
    return value


def _order(level: object) -> tuple[int, float, str]:
    """Numbers in numeric order, then texts (lists of legs) by length and text."""
    if isinstance(level, int | float | np.number):
        return 0, float(level), ""
    return 1, float(len(str(level))), str(level)


def _rate_values(df: pd.DataFrame, rate: str) -> pd.Series:
    """1 per run where the rate's event happened; "ok" is the run's status; a null
    (not judged, e.g. validity of a run too short to judge) counts as not happened."""
    if rate == "ok":
        return (df["status"] == "ok").astype(float)
    return df[rate].astype("boolean").fillna(False).astype(float)


def mann_whitney(a: np.ndarray, b: np.ndarray) -> float:
    """Two-sided Mann–Whitney U p-value: exact without ties (10 seeds a side are within
    reach of the exact distribution), the normal approximation with ties."""
    tied = np.unique(np.concatenate([a, b])).size < a.size + b.size
    method = "asymptotic" if tied else "exact"
    return float(stats.mannwhitneyu(a, b, alternative="two-sided", method=method).pvalue)


def condition_table(df: pd.DataFrame, study: Study) -> pd.DataFrame:
    """Per level: seeds, each metric's mean and bootstrap interval, each rate's k/n and
    Wilson interval, and the test against the reference level."""
    df = df.assign(level=df[study.factor].map(_level))
    ref = df[df["level"] == _level(study.reference)]
    ok_ref = ref[ref["status"] == "ok"]
    rows = []
    for i, (level, g) in enumerate(sorted(df.groupby("level"), key=lambda kv: _order(kv[0]))):
        row: dict[str, object] = {"level": level, "seeds": int(g["seed"].nunique())}
        ok = g[g["status"] == "ok"]
        for m in study.metrics:
            label, factor = SHOWN[m]
            v = pd.to_numeric(ok[m], errors="coerce").to_numpy(dtype=float) * factor
            mean, lo, hi = bootstrap_interval(v, seed=i)
            r = pd.to_numeric(ok_ref[m], errors="coerce").to_numpy(dtype=float) * factor
            r, w = r[np.isfinite(r)], v[np.isfinite(v)]
            p = (
                mann_whitney(w, r)
                if level != _level(study.reference) and w.size and r.size
                else math.nan
            )
            row.update({f"{m}": mean, f"{m}_lo": lo, f"{m}_hi": hi, f"{m}_p": p})
        for rate in study.rates:
            k, n = int(_rate_values(g, rate).sum()), len(g)
            k_ref, n_ref = int(_rate_values(ref, rate).sum()), len(ref)
            lo, hi = wilson(k, n)
            p = fisher_exact(k, n, k_ref, n_ref) if level != _level(study.reference) else math.nan
            row.update(
                {f"{rate}_k": k, f"{rate}_n": n, f"{rate}_lo": lo, f"{rate}_hi": hi, f"{rate}_p": p}
            )
        rows.append(row)
    return pd.DataFrame(rows)


def trend(df: pd.DataFrame, factor: str, metric: str) -> tuple[float, float, int]:
    """Spearman's ρ of a metric against an ordered factor over every ok run, p, n."""
    ok = df[df["status"] == "ok"]
    x = pd.to_numeric(ok[factor], errors="coerce").to_numpy(dtype=float)
    y = pd.to_numeric(ok[metric], errors="coerce").to_numpy(dtype=float)
    keep = np.isfinite(x) & np.isfinite(y)
    if keep.sum() < 3:
        return math.nan, math.nan, int(keep.sum())
    rho, p = stats.spearmanr(x[keep], y[keep])
    return float(rho), float(p), int(keep.sum())


def plot_study(table: pd.DataFrame, study: Study, path: Path) -> None:
    """One panel per metric and rate: the level's mean (or rate) with its interval."""
    panels = [*study.metrics, *study.rates]
    cols = min(4, len(panels))
    rows = int(np.ceil(len(panels) / cols))
    fig = Figure(figsize=(3.6 * cols, 3.0 * rows))
    axes = np.atleast_1d(fig.subplots(rows, cols)).ravel()
    x = np.arange(len(table))
    labels = [str(v) for v in table["level"]]
    for ax, name in zip(axes, panels):
        if name in study.metrics:
            y, lo, hi = table[name], table[f"{name}_lo"], table[f"{name}_hi"]
            ax.set_ylabel(SHOWN[name][0])
        else:
            y = table[f"{name}_k"] / table[f"{name}_n"]
            lo, hi = table[f"{name}_lo"], table[f"{name}_hi"]
            ax.set_ylabel(f"{name} rate")
            ax.set_ylim(-0.05, 1.05)
        err = np.vstack([np.maximum(y - lo, 0), np.maximum(hi - y, 0)])
        ax.errorbar(x, y, yerr=err, fmt="o", color="#222", capsize=4)
        ax.set_xticks(x, labels, rotation=30, ha="right", fontsize=8)
        ax.grid(alpha=0.3)
    for ax in axes[len(panels) :]:
        ax.axis("off")
    fig.suptitle(f"{study.title}: mean or rate over seeds, 95 % intervals", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def _fmt(v: object, digits: int = 3) -> str:
    if isinstance(v, float):
        return "—" if not math.isfinite(v) else f"{v:.{digits}g}"
    return str(v)


def markdown_table(table: pd.DataFrame, study: Study) -> str:
    head = ["level", "seeds"]
    for m in study.metrics:
        head.append(f"{SHOWN[m][0]} [95 % CI] (p vs ref.)")
    for r in study.rates:
        head.append(f"{r} k/n [Wilson 95 %] (Fisher p)")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in table.to_dict("records"):
        cells = [str(row["level"]), str(row["seeds"])]
        for m in study.metrics:
            cells.append(
                f"{_fmt(row[m])} [{_fmt(row[m + '_lo'])}, {_fmt(row[m + '_hi'])}]"
                + (f" (p = {_fmt(row[m + '_p'], 2)})" if math.isfinite(row[m + "_p"]) else "")
            )
        for r in study.rates:
            cells.append(
                f"{row[r + '_k']}/{row[r + '_n']} [{_fmt(row[r + '_lo'], 2)}, "
                f"{_fmt(row[r + '_hi'], 2)}]"
                + (f" (p = {_fmt(row[r + '_p'], 2)})" if math.isfinite(row[r + "_p"]) else "")
            )
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _design_sweep(results: Path, name: str, figure: Path) -> tuple | None:
    """The indices of the design sweep ``results/name`` (`sensitivity`'s four), their
    figure written to ``figure``; None, saying so, when the sweep has no summary."""
    from centipede.analysis.sensitivity import sensitivity
    from centipede.report.sensitivity import plot_indices

    sweep = results / name
    if not (sweep / "summary.parquet").exists():
        print(f"skipped {name}: no {sweep / 'summary.parquet'}")
        return None
    design, means, indices, skipped = sensitivity(sweep)
    plot_indices(indices, design.method, figure)
    return design, means, indices, skipped


def sensitivity_section(results: Path, figures: Path) -> str:
    found = _design_sweep(results, "sensitivity_morris", figures / "gait_sensitivity.png")
    if found is None:
        return ""
    design, means, indices, skipped = found
    lines = [
        "## sensitivity_morris",
        "",
        f"{len(design.points)} points, {int(means['jobs'].sum())} with a run that ended ok; "
        f"metrics left out: {skipped or 'none'}.",
        "",
        "| metric | parameter | μ* [± 95 %] | μ | σ | trajectories |",
        "|---|---|---|---|---|---|",
    ]
    for m, g in indices.groupby("metric", sort=False):
        for r in g.sort_values("mu_star", ascending=False).itertuples():
            lines.append(
                f"| {m} | {r.parameter} | {r.mu_star:.3g} ± {r.mu_star_conf:.2g} | "
                f"{r.mu:.3g} | {r.sigma:.3g} | {r.trajectories} |"
            )
    return "\n".join(lines)


def sobol_section(results: Path, figures: Path) -> str:
    """S1 and ST with their 95 % intervals, ST − S1 (the share of variance a parameter
    owes to its interactions), and the same indices from the design's first half (its
    first N/2 base samples: the nested sequence's smaller design) to judge N."""
    from centipede.analysis.sensitivity import sobol_indices

    found = _design_sweep(results, "sensitivity_sobol", figures / "gait_sobol.png")
    if found is None:
        return ""
    design, means, indices, skipped = found
    half = int(design.settings["samples"]) // 2
    earlier = pd.concat(
        [sobol_indices(design, means, [m], base_samples=half) for m in indices["metric"].unique()]
    ).set_index(["metric", "parameter"])
    n = int(design.settings["samples"])
    lines = [
        "## sensitivity_sobol",
        "",
        "![Sobol' indices](figures/gait_sobol.png)",
        "",
        f"{len(design.points)} points (N = {n} base samples × {len(design.names) + 2}), "
        f"{int(means['jobs'].sum())} with a run that ended ok; metrics left out: "
        f"{'; '.join(skipped.values()) or 'none'}. ± is SALib's 95 % bootstrap "
        f"half-width; the last column is the same design's first {half} base samples.",
        "",
        f"| metric | parameter | S1 [± 95 %] | ST [± 95 %] | ST − S1 | S1, ST at N = {half} |",
        "|---|---|---|---|---|---|",
    ]
    for m, g in indices.groupby("metric", sort=False):
        for r in g.sort_values("ST", ascending=False).itertuples():
            e = earlier.loc[(m, r.parameter)]
            lines.append(
                f"| {m} | {r.parameter} | {r.S1:.2f} ± {r.S1_conf:.2f} | "
                f"{r.ST:.2f} ± {r.ST_conf:.2f} | {r.ST - r.S1:+.2f} | "
                f"{e['S1']:.2f}, {e['ST']:.2f} |"
            )
    sums = indices.groupby("metric", sort=False)["S1"].sum()
    lines += ["", "Σ S1 per metric (1 for an additive model; the rest is interaction):", ""]
    lines += [f"- {m}: {v:.2f}" for m, v in sums.items()]
    return "\n".join(lines)


def scaling_lines(df: pd.DataFrame) -> list[str]:
    """The power laws of the wave number and the spacing against the leg span L over
    every ok run: the invariant W·d/L ≈ 1 at a fixed d predicts W ∝ L (α = 1), d ∝ L⁰."""
    ok = df[df["status"] == "ok"]
    span = pd.to_numeric(ok["leg_span"], errors="coerce").to_numpy(dtype=float)
    lines = ["", "Power laws against the leg span L = (N − 1) × 4 mm over every ok run:", ""]
    for i, m in enumerate(("wave_number_lags", "foothold_spacing_mean", "stride_length")):
        if m not in ok:
            continue
        y = pd.to_numeric(ok[m], errors="coerce").to_numpy(dtype=float)
        a, lo, hi = power_law_exponent(span, y, seed=i)
        lines.append(f"- {m} ∝ L^α: α = {a:.3f} [{lo:.3f}, {hi:.3f}] (95 % bootstrap)")
    return lines


def animal_section(results: Path, figures: Path) -> str:
    """The animal search's trials (every one's distance recomputed from its summary
    row by the objective's own function), its best point re-run over seeds against the
    default robot at the same duration (n_legs_study's N = 20), and the figure."""
    from centipede.analysis.animal import TARGET_BLC, TARGET_WAVES, admissible, animal_distance

    path = results / "animal_search" / "summary.parquet"
    if not path.exists():
        print(f"skipped animal_search: no {path}")
        return ""
    trials = pd.read_parquet(path)
    rows = trials.to_dict("records")
    trials = trials.assign(
        animal_distance=[animal_distance(r) for r in rows],
        admissible=[admissible(r) for r in rows],
    )
    params = [c for c in trials.columns if c.startswith(("controller.", "robot."))]
    best = trials.sort_values("animal_distance").head(5)
    lines = [
        "## animal_search",
        "",
        "![animal search](figures/gait_animal_search.png)",
        "",
        f"{len(trials)} trials, {int(trials['admissible'].sum())} admissible (ok, physically "
        f"valid, retrograde, converged); target W = {TARGET_WAVES:g}, "
        f"{TARGET_BLC:g} BL / cycle. The five closest:",
        "",
        "| trial | distance | W | BL / cycle | d (mm) | R | admissible | "
        + " | ".join(p.split(".", 1)[1] for p in params)
        + " |",
        "|" + "---|" * (7 + len(params)),
    ]
    for r in best.to_dict("records"):
        lines.append(
            f"| {r['job']} | {_fmt(r['animal_distance'])} | {_fmt(r['wave_number_lags'])} | "
            f"{_fmt(r['speed_body_lengths_per_cycle'])} | "
            f"{_fmt(r['foothold_spacing_mean'] * 1e3)} | {_fmt(r['order_parameter_mean'])} | "
            f"{r['admissible']} | " + " | ".join(_fmt(r[p], 3) for p in params) + " |"
        )
    seeds_path = results / "animal_best" / "summary.parquet"
    default_path = results / "n_legs_study" / "summary.parquet"
    reruns = pd.DataFrame()
    if seeds_path.exists() and default_path.exists():
        reruns = pd.read_parquet(seeds_path).assign(condition="best")
        default = pd.read_parquet(default_path)
        default = default[default["robot.n_legs"] == 20].assign(condition="default")
        both = pd.concat([default, reruns], ignore_index=True)
        both["animal_distance"] = [animal_distance(r) for r in both.to_dict("records")]
        study = Study(
            "animal_best",
            "condition",
            "default",
            (
                "animal_distance",
                "wave_number_lags",
                "speed_body_lengths_per_cycle",
                "foothold_spacing_mean",
                "stride_length",
                "step_period",
                "duty_factor",
                "speed",
                "order_parameter_mean",
                "wave_spacing_ratio",
                "touchdowns_on_front_foothold",
            ),
            ("ok", "converged", "physically_valid"),
            "The search's best point over seeds against the default robot",
        )
        lines += [
            "",
            "The best point over seeds (`animal_best`), against the default robot at the "
            "same 10 s (n_legs_study, N = 20):",
            "",
            markdown_table(condition_table(both, study), study),
        ]
    plot_animal_search(trials, reruns, figures / "gait_animal_search.png")
    return "\n".join(lines)


def plot_animal_search(trials: pd.DataFrame, reruns: pd.DataFrame, path: Path) -> None:
    """W against BL / cycle of every trial (admissible or not), the best point's seeds
    and the animal; and the best distance so far against the trial."""
    from centipede.analysis.animal import TARGET_BLC, TARGET_WAVES

    fig = Figure(figsize=(11, 4.2))
    ax, hist = fig.subplots(1, 2)
    for flag, style, label in ((True, "o", "admissible"), (False, "x", "not admissible")):
        g = trials[trials["admissible"] == flag]
        ax.plot(g["speed_body_lengths_per_cycle"], g["wave_number_lags"], style, label=label)
    if len(reruns):
        ax.plot(
            reruns["speed_body_lengths_per_cycle"],
            reruns["wave_number_lags"],
            "s",
            mfc="none",
            color="#c44",
            label="best point, seeds",
        )
    ax.plot([TARGET_BLC], [TARGET_WAVES], "*", ms=16, color="#222", label="S. polymorpha")
    ax.set_xlabel("speed (body lengths / cycle)")
    ax.set_ylabel("wave number W")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    order = trials.sort_values("job")
    hist.plot(order["job"], order["animal_distance"], ".", color="#888")
    hist.plot(order["job"], order["animal_distance"].cummin(), "-", color="#222")
    hist.set_xlabel("trial")
    hist.set_ylabel("distance to the animal (best so far)")
    hist.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", type=Path, default=Path("results/multirun"))
    ap.add_argument("--out", type=Path, default=Path("docs"))
    args = ap.parse_args(argv)
    figures = args.out / "figures"
    figures.mkdir(parents=True, exist_ok=True)
    parts = [
        "# Gait and perturbation studies: the numbers",
        "",
        "Generated by `python -m experiments.gait_report` from the grids' summary.parquet "
        "(commands in its docstring); do not edit by hand. Means over seeds with 95 % "
        "bootstrap intervals; rates with Wilson 95 % intervals; p: Mann–Whitney U "
        "(metrics) or Fisher's exact test (rates) against the study's reference level.",
        "",
        sensitivity_section(args.results, figures),
        sobol_section(args.results, figures),
    ]
    for study in STUDIES:
        path = args.results / study.name / "summary.parquet"
        if not path.exists():
            print(f"skipped {study.name}: no {path}")
            continue
        df = pd.read_parquet(path)
        absent = [m for m in (*study.metrics, *study.rates) if m != "ok" and m not in df]
        if absent:
            print(f"{study.name}: no {absent} in its summary (re-analyse it): left out")
        study = replace(
            study,
            metrics=tuple(m for m in study.metrics if m not in absent),
            rates=tuple(r for r in study.rates if r not in absent),
        )
        table = condition_table(df, study)
        plot_study(table, study, figures / f"gait_{study.name}.png")
        parts += [
            "",
            f"## {study.name}: {study.title} (reference {study.reference})",
            "",
            f"![{study.name}](figures/gait_{study.name}.png)",
            "",
            markdown_table(table, study),
        ]
        if pd.api.types.is_numeric_dtype(df[study.factor]):
            parts += ["", f"Spearman's ρ against {study.factor} over every ok run:", ""]
            for m in study.metrics:
                rho, p, n = trend(df, study.factor, m)
                parts.append(f"- {m}: ρ = {rho:.3f}, p = {p:.2g}, n = {n}")
            if study.name == "n_legs_study":
                parts += scaling_lines(df)
            if study.name == "speed_study" and "converged" in df:
                ordered = df[df["converged"].astype("boolean").fillna(False).astype(bool)]
                parts += ["", "The same over the runs whose gait converged (ordered):", ""]
                for m in study.metrics:
                    rho, p, n = trend(ordered, study.factor, m)
                    parts.append(f"- {m}: ρ = {rho:.3f}, p = {p:.2g}, n = {n}")
    parts += ["", animal_section(args.results, figures)]
    out = args.out / "gait_tables.md"
    out.write_text("\n".join(parts) + "\n")
    print(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
