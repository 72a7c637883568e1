"""A Hydra multirun directory as one table, its aggregate plots and its HTML report.

`collect` reads every job directory (``<job number>_<overrides>`` with
``.hydra/overrides.yaml``) and, when ``multirun.yaml`` is that of Hydra's basic
sweeper, also lists the jobs it expects but that have no directory yet. One row per
job: ``job`` (number), ``job_dir``, the job's overrides as typed values, ``status``,
``reason`` and every scalar of its summary.json (nested dicts flattened with dots;
lists dropped, except ``metric_warnings`` joined with "; " and the validity failures
joined with ", "). It never raises on a job:

- ``missing``: no directory yet (not started), or a directory without run files (the
  job failed before recording, e.g. an invalid config);
- ``running``: a manifest but no summary yet — running, or killed outright (its
  ``*.arrows.partial`` streams remain; `centipede.recording.recover_partial` rescues
  them);
- ``incomplete``: a summary.json without its completion marker (stopped while writing
  its final state);
- ``corrupt``: an unreadable summary.json, or a recorded table that no longer matches
  the rows and SHA-256 its summary recorded (`centipede.run_dir.run_state`);
- ``mixed``: two directories record the same job number (a folder that two sweeps
  wrote into, before `experiments.callbacks.check_sweep_dir` refused that);
- otherwise the run's status (``ok``, ``diverged``, ``interrupted``, ``error``,
  ``invalid_config``).

The report shows no per-job figure (a sweep of hundreds of jobs must stay fast): the
study's outcome metrics per condition (the swept parameters other than the seed) with
95 % intervals over the seeds (`centipede.report.conditions`), an optimisation's
history for Optuna sweeps, the convergence-and-validity table (rates with Wilson
intervals and Fisher's exact test against the full controller, means with bootstrap
intervals over the seeds: `seed_table`), the statuses, and a compact job table linking
each job's report. The metrics are the experiment's ``report_metrics`` (conf/experiment/*.yaml),
else `DEFAULT_METRICS`.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any, cast

import pandas as pd

# Hydra's own job expansion (hydra-core is pinned below 1.4, where this path is stable).
from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.override_parser.overrides_parser import OverridesParser
from omegaconf import OmegaConf

from centipede.analysis.animal import OBJECTIVES
from centipede.analysis.definitions import METRICS, SUMMARY_KEYS
from centipede.analysis.metrics import has_metrics
from centipede.analysis.run_files import read_json_or_empty
from centipede.report.conditions import (
    SEED_OUTCOMES,
    condition_parameters,
    seed_statistics,
    value_key,
)
from centipede.report.html import (
    esc,
    figure,
    json_value,
    page,
    status_badge,
    table,
    text_cell,
    value_cell,
    warnings_list,
)
from centipede.report.sweep_plots import (
    metric_label,
    parameter_label,
    plot_conditions,
    plot_optimisation,
    plot_status,
    plotted,
    replicate_note,
    x_axis,
)
from centipede.run_dir import run_state

#: Metrics plotted per condition when the study declares no ``report_metrics``.
DEFAULT_METRICS = (
    "speed",
    "speed_body_lengths_per_s",
    "wave_number_lags",
    "wave_number_groups",
    "foothold_spacing_mean",
    "step_period",
    "duty_factor",
    "support_legs_mean",
    "support_legs_min",
)
_JOB_NAME = re.compile(r"^(\d+)_")
_PARSER = OverridesParser.create()


def _job_number(job_dir: Path) -> int | None:
    """The job number a directory's own record gives (``.hydra/hydra.yaml``), else the
    number its name starts with (directories written by hand or by older code)."""
    record = job_dir / ".hydra" / "hydra.yaml"
    if record.is_file():
        try:
            return int(OmegaConf.load(record).hydra.job.num)
        except Exception:  # an unreadable record: fall back to the name
            pass
    m = _JOB_NAME.match(job_dir.name)
    return int(m.group(1)) if m else None


def _scan(sweep_dir: Path) -> list[tuple[int, Path]]:
    """(job number, directory) of every subdirectory with .hydra/overrides.yaml."""
    out = []
    for d in sorted(Path(sweep_dir).iterdir()):
        if (d / ".hydra" / "overrides.yaml").is_file():
            num = _job_number(d)
            if num is not None:
                out.append((num, d))
    return out


def job_directories(sweep_dir: Path) -> dict[int, Path]:
    """Job number → job directory (the first, by name, if two claim one number: see
    `collect`)."""
    out: dict[int, Path] = {}
    for num, d in _scan(sweep_dir):
        out.setdefault(num, d)
    return out


def expected_jobs(sweep_dir: Path) -> list[list[str]] | None:
    """Override lists of every job Hydra's basic sweeper (or the design sweeper,
    `centipede.design`) launches for this multirun, in job order; None when there is no
    multirun.yaml or another sweeper made it."""
    path = Path(sweep_dir) / "multirun.yaml"
    if not path.exists():
        return None
    cfg = OmegaConf.load(path)
    sweeper = cfg.hydra.sweeper
    if sweeper.get("design") is not None:  # a design sweep: its points × the overrides
        from centipede.design import design_jobs

        design = cast(dict[str, Any], OmegaConf.to_container(sweeper.design, resolve=True))
        return design_jobs(design, list(cfg.hydra.overrides.task), _PARSER)
    if not str(sweeper.get("_target_", "")).endswith("BasicSweeper"):
        return None
    params = sweeper.get("params") or {}
    args = [f"{k}={v}" for k, v in params.items()] + list(cfg.hydra.overrides.task)
    try:
        overrides = _PARSER.parse_overrides(args)
        return BasicSweeper.split_arguments(overrides, None)[0]
    except Exception:  # a sweep the parser cannot expand alone (e.g. a glob): dirs only
        return None


def parse_overrides(overrides: list[str]) -> dict[str, Any]:
    """``key=value`` strings as key → typed value, as Hydra types them: ``seed=3`` an
    int, ``terrain.width=0.008`` a float, ``'terrain.width=[0.004,0.006]'`` a list of
    floats, ``controller=reflex`` a string. A dict value stays as its text."""
    out: dict[str, Any] = {}
    for text in overrides:
        try:
            o = _PARSER.parse_override(text)
            value = o.value()
            out[o.get_key_element().lstrip("+~")] = (
                text.partition("=")[2] if isinstance(value, dict) else value
            )
        except Exception:  # not a plain override: keep the text
            key, _, value = text.partition("=")
            out[key.lstrip("+~")] = value
    return out


#: List keys of summary.json kept in the table as text, with their separators.
JOINED = {"metric_warnings": "; ", "validity_failures": ", ", "crossing_validity_failures": ", "}


def _scalars(summary: dict[str, Any]) -> dict[str, Any]:
    out = {}
    for key, value in _flatten(summary).items():
        if key in JOINED:
            out[key] = JOINED[key].join(value or [])
        elif key != "traceback" and not isinstance(value, (list, tuple)):
            out[key] = value
    return out


def _flatten(d: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in d.items():
        if isinstance(value, dict):
            out.update(_flatten(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def job_state(job_dir: Path | None, verify: bool = True) -> dict[str, Any]:
    """``status``, ``reason`` and the summary scalars of one job directory, as
    `centipede.run_dir.run_state` reads it (the marker checked, and the tables unless
    ``verify`` is False)."""
    state = run_state(job_dir, verify)
    summary = state["summary"]
    return {
        "status": state["status"],
        "reason": state["reason"],
        **_scalars(
            {
                k: v
                for k, v in summary.items()
                if k not in ("status", "reason", "complete", "tables")
            }
        ),
    }


def collect(sweep_dir: Path, verify: bool = True) -> pd.DataFrame:
    """One row per job of a multirun directory (see the module docstring). The swept
    override keys are in ``attrs["parameters"]``. ``verify=False`` skips hashing the
    jobs' tables (``corrupt`` is then not detected: for progress counts)."""
    sweep_dir = Path(sweep_dir)
    scanned = _scan(sweep_dir)
    dirs = job_directories(sweep_dir)
    claimants: dict[int, list[str]] = {}
    for num, found in scanned:
        claimants.setdefault(num, []).append(found.name)
    expected = expected_jobs(sweep_dir) or []
    rows, keys = [], {}
    for num in sorted(set(dirs) | set(range(len(expected)))):
        d = dirs.get(num)
        if d is not None:
            overrides = cast(
                list[str], OmegaConf.to_container(OmegaConf.load(d / ".hydra" / "overrides.yaml"))
            )
        else:
            overrides = expected[num]
        params = parse_overrides(overrides)
        keys.update(dict.fromkeys(params))
        state = job_state(d, verify)
        if len(claimants.get(num, [])) > 1:  # a folder holding two sweeps
            state = {
                "status": "mixed",
                "reason": f"directories {claimants[num]} all say "
                f"they are job {num}: two sweeps share "
                f"this folder",
            }
        rows.append({"job": num, "job_dir": d.name if d else None, **params, **state})
    front = ["job", "job_dir", *keys, "status", "reason"]
    df = pd.DataFrame(rows)
    if df.empty:
        df = pd.DataFrame(columns=front)
    df = df[front + [c for c in df.columns if c not in front]]
    df.attrs["parameters"] = list(keys)
    return df


def swept_parameters(df: pd.DataFrame) -> list[str]:
    """The override keys that take more than one value across the jobs.

    A job that lacks a key (it ran at its config's default) counts as a value of its
    own, shown as missing: an override key names no config path for a group choice
    (``terrain=gaps``), so the table cannot tell in general whether that default equals
    the value the other jobs set. A key set by some jobs only is therefore swept."""
    return [
        p for p in df.attrs.get("parameters", []) if df[p].map(value_key).nunique(dropna=True) > 1
    ]


def sweep_settings(sweep_dir: Path) -> dict[str, Any]:
    """From multirun.yaml: the command's overrides (``task``), the study's
    ``report_metrics``, ``objective``, and the sweeper (``optuna``, ``maximise``)."""
    path = Path(sweep_dir) / "multirun.yaml"
    if not path.exists():
        return {
            "task": [],
            "report_metrics": [],
            "objective": None,
            "optuna": False,
            "maximise": True,
        }
    cfg: Any = OmegaConf.load(path)  # a mapping: Hydra writes multirun.yaml
    sweeper = cfg.hydra.get("sweeper") or {}
    return {
        "task": list(cfg.hydra.overrides.task),
        "report_metrics": list(cfg.get("report_metrics") or []),
        "objective": cfg.get("objective"),
        "optuna": "optuna" in str(sweeper.get("_target_", "")).lower(),
        "maximise": str(sweeper.get("direction", "maximize")).startswith("max"),
    }


def report_metrics(df: pd.DataFrame, settings: dict[str, Any]) -> list[str]:
    """The study's declared outcome metrics (``report_metrics`` of its experiment
    config), else `DEFAULT_METRICS`; those some ok job has."""
    return plotted(df, settings["report_metrics"] or list(DEFAULT_METRICS))


def aggregate_figures(
    df: pd.DataFrame, out_dir: Path, settings: dict[str, Any]
) -> list[tuple[str, str]]:
    """Write the sweep's plots into ``out_dir``; (file name, caption) of each."""
    swept = swept_parameters(df)
    conditions = condition_parameters(df, swept)
    out = []
    metrics = report_metrics(df, settings)
    composite = OBJECTIVES.get(settings["objective"] or "")
    if composite is not None and settings["objective"] not in df:
        # a composite objective is not a summary column: the value each job returned
        # is recomputed from its row, by the same function
        df = df.assign(**{settings["objective"]: [composite(r) for r in df.to_dict("records")]})
    if settings["optuna"] and settings["objective"] in df:
        name = plot_optimisation(
            df,
            settings["objective"],
            conditions,
            out_dir / "optimisation.png",
            settings["maximise"],
        ).name
        out.append(
            (
                name,
                f"Optimisation of {settings['objective']}: every trial and the "
                f"best so far, and the objective against each searched "
                f"parameter (colour: trial).",
            )
        )
    elif metrics:
        x, by = x_axis(df, conditions)
        name = plot_conditions(df, x, by, metrics, out_dir / "conditions.png").name
        out.append(
            (
                name,
                "Outcome metrics per condition"
                + (
                    f" (x: {x}" + (f"; one series per {', '.join(by)}" if by else "") + ")"
                    if x
                    else " (all jobs)"
                )
                + f": {replicate_note(df, conditions)}. Jobs with status ok.",
            )
        )
    out.append(
        (
            plot_status(df, swept, out_dir / "status.png").name,
            "Job statuses per value of each swept parameter.",
        )
    )
    return out


def _links(job_dir: Any, out_dir: Path, sweep_dir: Path) -> str:
    if job_dir is None or pd.isna(job_dir):
        return ""
    target = sweep_dir / str(job_dir)
    report = target / "report" / "index.html"
    href = os.path.relpath(report if report.exists() else target, out_dir)
    return f' <a href="{esc(href)}">{"report" if report.exists() else "files"}</a>'


def jobs_table(df: pd.DataFrame, columns: list[str], out_dir: Path, sweep_dir: Path) -> str:
    """The compact job table: job (with a link to its report or files), the swept
    parameters, status, reason and the study's metrics, each header with its unit."""
    header = ["job", *columns]
    rows = []
    for _, r in df.iterrows():
        cells = [
            f'<td data-job="{int(r["job"])}" data-key="job">{int(r["job"])}'
            f"{_links(r['job_dir'], out_dir, sweep_dir)}</td>"
        ]
        for c in columns:
            if c == "status":
                cells.append(
                    f'<td data-job="{int(r["job"])}" data-key="status" '
                    f'data-value="{esc(json_value(r[c]))}">{status_badge(r[c])}</td>'
                )
            elif c == "reason":
                text = "" if r[c] is None or r[c] is pd.NA else str(r[c])
                short = text if len(text) <= 80 else text[:77] + "…"
                cells.append(f'<td title="{esc(text)}">{esc(short)}</td>')
            else:
                cells.append(value_cell(r[c], job=int(r["job"]), key=c))
        rows.append(cells)
    return table(
        [
            metric_label(h) if h in METRICS or h in SUMMARY_KEYS else parameter_label(h)
            for h in header
        ],
        rows,
    )


def seed_table(df: pd.DataFrame) -> str:
    """The convergence-and-validity table (`seed_statistics`) as HTML: per condition
    and metric the rate or mean, its 95 % interval (Wilson; bootstrap over the seeds),
    n, and Fisher's exact p against the reference condition."""
    stats = seed_statistics(df, condition_parameters(df, swept_parameters(df)))
    if stats.empty:
        return "<p>No ok job: no statistics.</p>"
    rows = [
        [
            text_cell(r.condition),
            text_cell(metric_label(r.metric)),
            value_cell(r.centre, key=r.metric, condition=r.condition),
            value_cell(r.low),
            value_cell(r.high),
            value_cell(int(r.n)),
            value_cell(r.fisher_p) if r.metric in SEED_OUTCOMES else text_cell(""),
        ]
        for r in stats.itertuples(index=False)
    ]
    reference = stats.attrs["reference"]
    return (
        f"<p>Rates (converged, physically valid, crossing success) with 95 % Wilson "
        f"intervals and Fisher's exact p-value against <b>{esc(reference)}</b>; means "
        f"with 95 % percentile-bootstrap intervals over the seeds (9999 resamples, "
        f"seed 0). Jobs with status ok; definitions in docs/analysis.md.</p>"
        + table(["condition", "metric", "rate or mean", "low", "high", "n", "Fisher p"], rows)
    )


def _missing_metrics(df: pd.DataFrame, sweep_dir: Path) -> list[int]:
    """Jobs with status ok whose summary.json predates the current metrics."""
    out = []
    for r in df[df["status"] == "ok"].itertuples(index=False):
        summary = read_json_or_empty(sweep_dir / str(r.job_dir) / "summary.json")
        if not has_metrics(summary):
            out.append(int(r.job))
    return out


def write_multirun_report(sweep_dir: Path, out_dir: Path) -> Path:
    """Write ``out_dir``/index.html (+ summary.csv and the plots) for a multirun."""
    sweep_dir = Path(sweep_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    df = collect(sweep_dir)
    df.to_csv(out_dir / "summary.csv", index=False)
    settings = sweep_settings(sweep_dir)
    figures = "".join(
        figure(name, caption) + f'<p class="svg"><a href="'
        f'{esc(Path(name).with_suffix(".svg"))}">SVG</a></p>'
        for name, caption in aggregate_figures(df, out_dir, settings)
    )
    counts = df["status"].value_counts()
    warnings = [
        f"job {int(r.job)}: {r.status} ({r.reason})"
        for r in df.itertuples(index=False)
        if r.status != "ok"
    ]
    stale = _missing_metrics(df, sweep_dir)
    if stale:
        warnings.append(
            f"jobs {stale} have no metrics in their summary.json (re-run "
            f"with --reanalyse to compute them)"
        )
    swept = swept_parameters(df)
    metrics = report_metrics(df, settings)
    columns = [*swept, "status", "reason", *metrics]
    body = f"""
<h1>Multirun report: {esc(sweep_dir.resolve().name)}</h1>
<p>{esc(str(sweep_dir.resolve()))}: {len(df)} jobs;
{" ".join(f"{status_badge(s)} {n}" for s, n in counts.items())}</p>
<p>Sweep: <code>{esc(" ".join(settings["task"]))}</code>; swept:
{esc(", ".join(swept) or "nothing")}; conditions:
{esc(", ".join(condition_parameters(df, swept)) or "one (only the seed varies)")}.</p>
<nav><a href="#figures">Figures</a> · <a href="#statistics">Convergence and validity</a> ·
<a href="#warnings">Warnings</a> ·
<a href="#jobs">Jobs</a> · <a href="summary.csv">summary.csv</a> (every column)</nav>
<h2 id="figures">Figures</h2>
{figures}
<h2 id="statistics">Convergence and validity</h2>
{seed_table(df)}
<h2 id="warnings">Warnings</h2>
{warnings_list(warnings)}
<h2 id="jobs">Jobs</h2>
<p>Swept parameters, status and the study's metrics (SI; definitions in
docs/analysis.md); every summary number of every job is in
<a href="summary.csv">summary.csv</a> and <code>load_sweep()</code>.</p>
<div class="scroll">{jobs_table(df, columns, out_dir, sweep_dir)}</div>
"""
    path = out_dir / "index.html"
    path.write_text(page(f"Multirun report {sweep_dir.name}", body))
    return path
