"""Speed and memory of the simulation loop on each engine (a benchmark, not a test).

    .venv/bin/python -m benchmarks.bench_loop [--engine pybullet mujoco]
        [--legs 10 20 30] [--duration 5] [--repeats 3]

For each engine and N it measures, on the default flat-ground run (median of
``--repeats`` runs, each in a fresh process so nothing is shared between them):

- the real-time factor of the whole loop (physics, sensing, controller, recording at
  the default rate), as `centipede.simulation.run` reports it;
- the real-time factor of physics alone (`Engine.advance` with fixed commands, the robot
  standing in its initial state: for PyBullet the Python spring forces and the engine
  step, for MuJoCo `mj_step` in C), and of the engine's own step within it;
- the split of the loop's time between physics, sensing, controller and recording;
- the peak resident memory of a 20 s run at N = 20 (``ru_maxrss`` of its process).

Numbers and the machine they were taken on go into benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]


def _compose(n_legs: int, duration: float, engine: str = "pybullet"):
    """The default flat-ground run at N legs; ``engine`` is an engine name, or
    "mujoco:middle" for MuJoCo with its tree rooted at the middle segment
    (``engine.tree_root``, docs/engines.md)."""
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from centipede.config import register_configs

    register_configs()
    with initialize_config_dir(version_base="1.3", config_dir=str(REPO / "centipede" / "conf")):
        # the ground starts a body length and 0.1 m behind the head (x = 0)
        x_start = -(0.004 * n_legs + 0.1)
        name, _, root = engine.partition(":")
        cfg = compose(
            "config",
            overrides=[
                f"engine={name}",
                *([f"engine.tree_root={root}"] if root else []),
                f"robot.n_legs={n_legs}",
                f"sim.duration={duration}",
                f"terrain.x_start={x_start}",
            ],
        )
    return OmegaConf.to_object(cfg)


def measure_loop(n_legs: int, duration: float, engine: str = "pybullet") -> dict:
    """One instrumented run: total RTF and the split of the loop's wall time."""
    import centipede.simulation as simulation

    timers = {"physics": 0.0, "sensing": 0.0, "controller": 0.0, "recording": 0.0}

    def timed(fn, key):
        def wrapper(*args, **kwargs):
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                timers[key] += time.perf_counter() - t0

        return wrapper

    original_init = simulation.Simulation.__init__

    def instrumented_init(self, cfg, world, recorder, init, terrain):
        original_init(self, cfg, world, recorder, init, terrain)
        world.advance = timed(world.advance, "physics")
        world.joint_state = timed(world.joint_state, "sensing")
        world.pose = timed(world.pose, "sensing")
        world.contacts = timed(world.contacts, "sensing")
        world.engine_warning = timed(world.engine_warning, "sensing")
        self.controller.step = timed(self.controller.step, "controller")
        recorder.sample = timed(recorder.sample, "recording")
        recorder.event_rows = timed(recorder.event_rows, "recording")

    simulation.Simulation.__init__ = instrumented_init
    cfg = _compose(n_legs, duration, engine)
    with tempfile.TemporaryDirectory() as tmp:
        summary = simulation.run(cfg, Path(tmp))
    loop_total = sum(timers.values())
    return {
        "rtf": summary["real_time_factor"],
        "status": summary["status"],
        "split": {k: v / loop_total for k, v in timers.items()},
    }


def measure_physics(n_legs: int, duration: float, engine: str = "pybullet") -> dict:
    """Physics alone: the same world advanced with fixed commands, no sensing/control."""
    from centipede.engine import make_world
    from centipede.initial_state import random_initial_state
    from terrains import build_terrain

    cfg = _compose(n_legs, duration, engine)
    terrain = build_terrain(cfg.terrain)
    init = random_initial_state(
        cfg.robot, cfg.controller, terrain, np.random.default_rng(0), cfg.sim.initial_clearance
    )
    steps = int(round(duration / cfg.engine.physics_dt))
    in_engine = [0.0]
    if engine == "pybullet":
        import pybullet

        engine_step = pybullet.stepSimulation

        def timed_step(**kwargs):
            t0 = time.perf_counter()
            engine_step(**kwargs)
            in_engine[0] += time.perf_counter() - t0

        pybullet.stepSimulation = timed_step  # this process only: it exits after measuring
    with tempfile.TemporaryDirectory() as tmp, make_world(cfg, terrain, Path(tmp)) as world:
        world.set_pose(init.pose, init.pose.hip, init.natural_length)
        t0 = time.perf_counter()
        world.advance(steps)
        physics = time.perf_counter() - t0
    return {
        "rtf_physics": duration / physics,
        "rtf_engine_step": duration / (in_engine[0] or physics),
    }


def _child(kind: str, n_legs: int, duration: float, engine: str) -> dict:
    """Run one measurement in a fresh interpreter; add its peak RSS (MB)."""
    code = (
        "import json, resource, sys; from benchmarks.bench_loop import measure_loop, "
        f"measure_physics; r = measure_{kind}({n_legs}, {duration}, {engine!r}); "
        "r['peak_rss_mb'] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024; "
        "print(json.dumps(r))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, check=True
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--engine",
        nargs="+",
        default=["pybullet", "mujoco"],
        help='engines: pybullet, mujoco, "mujoco:middle" (MuJoCo rooted at the middle)',
    )
    ap.add_argument(
        "--legs",
        type=int,
        nargs="+",
        default=[10, 20, 30, 39],
        help="robot sizes (PyBullet runs those ≤ its limit)",
    )
    ap.add_argument(
        "--mujoco-legs",
        type=int,
        nargs="+",
        default=[10, 20, 41, 70, 100],
        help="robot sizes on MuJoCo",
    )
    ap.add_argument("--duration", type=float, default=5.0, help="simulated s per speed run")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--memory-duration", type=float, default=20.0)
    args = ap.parse_args()
    print(
        f"machine: {platform.processor() or platform.machine()}, "
        f"{platform.python_implementation()} {platform.python_version()}"
    )
    print(
        "\n| engine | N | loop RTF | physics-only RTF | engine-step RTF | loop / physics time "
        "| physics | sensing | controller | recording | peak RSS, 20 s run |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for engine in args.engine:
        cost = {}
        for n in args.mujoco_legs if engine.startswith("mujoco") else args.legs:
            duration = args.duration if n <= 41 else max(1.0, args.duration / 5)
            loops = [_child("loop", n, duration, engine) for _ in range(args.repeats)]
            phys = [_child("physics", n, duration, engine) for _ in range(args.repeats)]
            memory = _child("loop", n, args.memory_duration, engine) if n == 20 else None
            rtf = statistics.median(r["rtf"] for r in loops)
            rtf_phys = statistics.median(r["rtf_physics"] for r in phys)
            rtf_step = statistics.median(r["rtf_engine_step"] for r in phys)
            split = {k: statistics.median(r["split"][k] for r in loops) for k in loops[0]["split"]}
            cost[n] = 1.0 / rtf
            mem = f"{memory['peak_rss_mb']:.0f} MB" if memory else "—"
            print(
                f"| {engine} | {n} | {rtf:.3f} | {rtf_phys:.3f} | {rtf_step:.3f} | "
                f"{rtf_phys / rtf:.2f} | {split['physics']:.0%} | {split['sensing']:.0%} | "
                f"{split['controller']:.0%} | {split['recording']:.0%} | {mem} |",
                flush=True,
            )
        if len(cost) > 1:
            ns = np.array(sorted(cost))
            slope = np.polyfit(np.log(ns), np.log([cost[k] for k in ns]), 1)[0]
            print(
                f"| {engine} | cost ∝ N^{slope:.2f} (wall s per simulated s, N = "
                f"{', '.join(map(str, ns))}) | | | | | | | | | |"
            )


if __name__ == "__main__":
    main()
