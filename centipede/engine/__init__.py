"""The physics engines behind one interface (`centipede.engine.interface.Engine`).

Each adapter is the only importer of its engine: `pybullet_world` (PyBullet, the
reference) and `mujoco_world` (MuJoCo). `make_world` builds the one a run's config names;
the MuJoCo adapter is imported only when it is asked for.
"""

from __future__ import annotations

from pathlib import Path

from centipede.config import MujocoConfig, PybulletConfig, RunConfig
from centipede.engine.interface import ContactReading, DeepestContact, Engine, UnstableStepError
from terrains.model import Terrain


def make_world(cfg: RunConfig, terrain: Terrain, out_dir: Path) -> Engine:
    """The world of ``cfg.engine`` with ``terrain`` and the robot of ``cfg.robot``;
    the PyBullet adapter writes the robot's URDF into ``out_dir``."""
    if isinstance(cfg.engine, MujocoConfig):
        from centipede.engine.mujoco_world import MujocoWorld

        return MujocoWorld(cfg.robot, cfg.sim, cfg.engine, terrain)
    if isinstance(cfg.engine, PybulletConfig):
        from centipede.engine.pybullet_world import PybulletWorld

        return PybulletWorld(cfg.robot, cfg.sim, cfg.engine, terrain, out_dir / "robot.urdf")
    raise TypeError(f"unknown engine config {type(cfg.engine).__name__}")


__all__ = ["ContactReading", "DeepestContact", "Engine", "UnstableStepError", "make_world"]
