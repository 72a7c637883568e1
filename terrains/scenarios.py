"""Scenario configs → terrain data."""

from __future__ import annotations

from centipede.config import TerrainConfig
from terrains.model import GroundPiece, Terrain


def flat(cfg: TerrainConfig) -> Terrain:
    """One piece of level ground from ``x_start`` to ``x_end``."""
    return Terrain(pieces=(GroundPiece("ground", cfg.x_start, cfg.x_end, cfg.top,
                                       cfg.thickness),))


_SCENARIOS = {"flat": flat}


def build_terrain(cfg: TerrainConfig) -> Terrain:
    """The terrain of a validated terrain config."""
    return _SCENARIOS[cfg.name](cfg)
