"""Run one simulation, or a grid of them, from the Hydra config.

Examples::

    python -m experiments.run
    python -m experiments.run robot.n_legs=12 sim.duration=8 seed=3
    python -m experiments.run report=true                # also write report/index.html
    python -m experiments.run -m seed=0,1,2               # a grid, in parallel (joblib)
    python -m experiments.run -m +experiment=gap_study    # a declared grid
    python -m experiments.run -m +experiment=gap_study resume=true   # finish it

The run directory is Hydra's output directory (under ``results/``).

Single runs exit 0 when the run finished (status "ok" or "diverged": both are results,
the summary says which), 2 for an invalid config, 1 for an error. In a grid nothing a
job does stops the others: an invalid config, an error, a divergence or a SIGTERM (a
cluster's time limit: status "interrupted") is written to the job's summary.json with
its reason, the job returns, and the grid's aggregation
(`experiments.callbacks`) counts it.

``resume=true`` skips every job whose directory already holds a finished run made with
the same config: status "ok" or "diverged", its completion marker set and its tables
intact (`centipede.run_dir.run_state`), and the config stored in its manifest equal to
the requested one (``resume``, ``report`` and ``objective`` aside: they do not change
the run). With ``resume=true`` a finished run of another config is run again, with a
warning naming the settings that differ (the grid was edited, or an upgrade added a
setting the stored run lacks: the directory's records then describe the new config).
Without ``resume=true`` a job refuses to overwrite any finished run.

A directory another process is writing is refused (exit 2; `centipede.run_dir.claim`)
and left untouched. ``objective=<summary key>`` makes the task return that number (for
sweepers that optimise, e.g. Optuna; a run without it scores NaN), or a composite of
the summary named in `centipede.analysis.animal.OBJECTIVES` (``animal_distance``).
"""

from __future__ import annotations

import json
import logging
import math
import sys
from pathlib import Path
from typing import Any, cast

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from centipede.analysis.animal import OBJECTIVES
from centipede.config import ConfigError, RunConfig, as_dict, register_configs
from centipede.manifest import write_json
from centipede.run_dir import RunDirBusy, RunDirUnwritable, run_state
from centipede.simulation import RunInterrupted, run
from experiments.naming import register_resolvers

log = logging.getLogger("experiments.run")
register_configs()
register_resolvers()

#: Statuses of a run that finished and need not run again.
FINISHED = ("ok", "diverged")
#: Config keys that do not change what is simulated (ignored when comparing configs).
NOT_SIMULATED = ("resume", "report", "objective")


def simulated_config(config: dict[str, Any]) -> dict[str, Any]:
    """A config (as plain dicts) without the keys that do not change the run."""
    return {k: v for k, v in config.items() if k not in NOT_SIMULATED}


def stored_config(out_dir: Path) -> dict[str, Any] | None:
    """The config a run directory's manifest says it ran, None if unreadable."""
    try:
        return json.loads((out_dir / "manifest.json").read_text()).get("config")
    except (OSError, ValueError, AttributeError):
        return None


def config_differences(stored: Any, requested: Any, prefix: str = "") -> list[str]:
    """Where two configs (plain dicts) differ, as ``key: stored → requested`` lines, a
    key absent on one side shown as ``(absent)``: why resume runs a finished job again
    (after an upgrade that added a setting, every job of a grid differs by it)."""
    if not (isinstance(stored, dict) and isinstance(requested, dict)):
        return [] if stored == requested else [f"{prefix}: {stored!r} → {requested!r}"]
    out = []
    for key in sorted(set(stored) | set(requested)):
        name = f"{prefix}.{key}" if prefix else str(key)
        if key not in stored or key not in requested:
            old = repr(stored[key]) if key in stored else "(absent)"
            new = repr(requested[key]) if key in requested else "(absent)"
            out.append(f"{name}: {old} → {new}")
        else:
            out += config_differences(stored[key], requested[key], name)
    return out


def finished_summary(out_dir: Path, cfg: RunConfig | None = None) -> dict[str, Any] | None:
    """The summary of a finished run in ``out_dir`` (of ``cfg``, when given), None if
    there is none."""
    state = run_state(out_dir)
    if state["status"] not in FINISHED:
        return None
    if cfg is not None:
        stored = stored_config(out_dir)
        if stored is None or simulated_config(stored) != simulated_config(
            json.loads(json.dumps(as_dict(cfg)))
        ):
            return None
    return state["summary"]


def _objective(summary: dict[str, Any], key: str) -> float:
    """The summary's number ``key``, or the composite of that name computed from the
    summary (`centipede.analysis.animal.OBJECTIVES`); NaN if it has none."""
    if key in OBJECTIVES:
        return OBJECTIVES[key](summary)
    if key not in summary and summary.get("status") == "ok":  # a typo, not a failed run
        numbers = sorted(k for k, v in summary.items() if isinstance(v, (int, float)))
        log.error(
            "objective=%s is not in the run's summary: every trial will score NaN. "
            "Composites: %s; summary numbers: %s",
            key,
            ", ".join(sorted(OBJECTIVES)),
            ", ".join(numbers),
        )
    value = summary.get(key)
    return float(value) if isinstance(value, (int, float)) and math.isfinite(value) else math.nan


def _refuse(message: str, grid: bool, run_cfg: RunConfig, result: dict[str, Any]) -> Any:
    """Stop a single run with exit code 2; in a grid, log and let the others go on."""
    if not grid:
        print(f"error: {message}", file=sys.stderr)
        sys.exit(2)
    log.error("job refused: %s", message)
    return math.nan if run_cfg.objective else result


@hydra.main(version_base="1.3", config_path="pkg://centipede.conf", config_name="config")
def main(cfg: DictConfig) -> Any:
    hydra_cfg = HydraConfig.get()
    grid = hydra_cfg.mode == RunMode.MULTIRUN
    out_dir = Path(hydra_cfg.runtime.output_dir)
    run_cfg = cast(RunConfig, OmegaConf.to_object(cfg))
    earlier = finished_summary(out_dir)
    if earlier is not None and not run_cfg.resume:
        return _refuse(
            f"{out_dir} already holds a finished run (status "
            f"{earlier['status']}): pass resume=true to skip finished jobs, "
            f"or choose another hydra.run.dir / hydra.sweep.dir",
            grid,
            run_cfg,
            earlier,
        )
    summary = finished_summary(out_dir, run_cfg) if earlier is not None else None
    if summary is not None:
        log.info("resume: %s is finished (status %s), skipped", out_dir, summary["status"])
    else:
        if earlier is not None:
            differences = config_differences(
                simulated_config(stored_config(out_dir) or {}),
                simulated_config(json.loads(json.dumps(as_dict(run_cfg)))),
            )
            log.warning(
                "resume: %s holds a finished run of another config (%s): running the "
                "requested config again in its place",
                out_dir,
                "; ".join(differences[:3])
                + (f"; and {len(differences) - 3} more" if len(differences) > 3 else ""),
            )
        try:
            summary = run(run_cfg, out_dir)
        except RunDirBusy as exc:  # the directory is someone else's: write nothing
            return _refuse(str(exc), grid, run_cfg, {"status": "busy", "reason": str(exc)})
        except RunDirUnwritable as exc:  # nothing can be recorded there: say so, exit 1
            if not grid:
                print(f"error: {exc.strerror}", file=sys.stderr)
                sys.exit(1)
            log.error("job failed: %s", exc.strerror)
            return math.nan if run_cfg.objective else {"status": "error", "reason": exc.strerror}
        except ConfigError as exc:
            write_json(
                out_dir / "summary.json",
                {"status": "invalid_config", "reason": str(exc), "complete": True},
            )
            return _refuse(
                str(exc), grid, run_cfg, {"status": "invalid_config", "reason": str(exc)}
            )
        except RunInterrupted:  # SIGTERM (a cluster's time limit, preemption, scancel)
            if not grid:
                raise
            # run() closed the files and wrote status "interrupted": this job stops here
            # and returns, so the grid still aggregates; resume=true re-runs it.
            summary = json.loads((out_dir / "summary.json").read_text())
        except Exception as exc:  # recorded by run() in summary.json with its traceback
            if not grid:
                raise
            log.exception("job failed: %s", exc)
            state = run_state(out_dir)
            summary = state["summary"] or {"status": state["status"], "reason": state["reason"]}
        log.info(
            "run: status %s, %.1f s simulated, distance %.4f m, %.2f× real time → %s",
            summary["status"],
            summary.get("sim_time") or 0.0,
            summary.get("distance") or 0.0,
            summary.get("real_time_factor") or 0.0,
            out_dir,
        )
        if summary["status"] != "ok":
            log.warning("run %s: %s", summary["status"], summary["reason"])
        if run_cfg.report:
            from centipede.report import write_report  # matplotlib only when asked for

            log.info("report: %s", write_report(out_dir))
    return _objective(summary, run_cfg.objective) if run_cfg.objective else summary


if __name__ == "__main__":
    main()
