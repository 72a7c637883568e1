"""Run one simulation from the Hydra config: `python -m experiments.run [overrides]`.

Examples::

    python -m experiments.run
    python -m experiments.run robot.n_legs=12 sim.duration=8 seed=3
    python -m experiments.run -m seed=0,1,2
    python -m experiments.run report=true        # also write report/index.html

The run directory is Hydra's output directory (under ``results/``). Exit codes: 0 when
the run finished (status "ok" or "diverged": both are results, the summary says which),
2 for an invalid config, 1 for an error.
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from centipede.config import ConfigError, RunConfig, register_configs
from centipede.simulation import run

log = logging.getLogger("experiments.run")
register_configs()


@hydra.main(version_base="1.3", config_path="../conf", config_name="config")
def main(cfg: DictConfig) -> dict:
    run_cfg: RunConfig = OmegaConf.to_object(cfg)
    out_dir = Path(HydraConfig.get().runtime.output_dir)
    try:
        summary = run(run_cfg, out_dir)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
    log.info("%s: status %s, %.1f s simulated, distance %.4f m, %.2f× real time → %s",
             "run", summary["status"], summary.get("sim_time") or 0.0,
             summary.get("distance") or 0.0, summary.get("real_time_factor") or 0.0, out_dir)
    if summary["status"] != "ok":
        log.warning("run %s: %s", summary["status"], summary["reason"])
    if run_cfg.report:
        from centipede.report import write_report  # matplotlib only when asked for

        log.info("report: %s", write_report(out_dir))
    return summary


if __name__ == "__main__":
    main()
