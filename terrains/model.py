"""The terrain data model, SI units."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class GroundPiece:
    """A solid box of ground spanning [x_start, x_end] (m) with its top at ``top`` (m)
    and ``thickness`` (m) below it. Its extent across the plane (y) is irrelevant to a
    planar robot and chosen by the engine adapter."""

    name: str
    x_start: float
    x_end: float
    top: float
    thickness: float

    @property
    def length(self) -> float:
        return self.x_end - self.x_start


@dataclass(frozen=True)
class Terrain:
    """Ground pieces of a run, in the order the engine creates them."""

    pieces: tuple[GroundPiece, ...]

    def height_at(self, x: np.ndarray) -> np.ndarray:
        """Top of the ground under each x (m); −inf where there is no ground."""
        x = np.asarray(x, dtype=float)
        top = np.full(x.shape, -np.inf)
        for p in self.pieces:
            inside = (x >= p.x_start) & (x <= p.x_end)
            top = np.where(inside, np.maximum(top, p.top), top)
        return top

    def layout(self) -> list[dict]:
        """The pieces as plain dicts (for the manifest)."""
        return [dict(name=p.name, x_start=p.x_start, x_end=p.x_end, top=p.top,
                     thickness=p.thickness) for p in self.pieces]
