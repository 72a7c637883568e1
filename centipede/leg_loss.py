"""Lost legs as the controllers see them: a mask over all legs, and who is in front.

Pure numpy, like the controllers that use it. A lost leg (``robot.lost_legs`` from the
start, ``robot.leg_loss_events`` during the run) takes no part in the gait: no rule
fires on it, it is held lifted (phase P = 1, never waiting), its leg-base angle stays
where it was (commanded angular velocity 0) and its leg is retracted to the shortest
length; the engine has switched its foot's collisions off, so it senses nothing.

The rules that look at "the leg in front" (C1, C2, the wait X of eq. 2 and the follow
length of eq. 3) take the leg `front_neighbours` names (docs/model_decisions.md):

- ``"nearest"``: the nearest working leg in front. The paper's C rules make a leg
  follow the foothold the leg in front has tested and its wait keeps the swing of a leg
  from starting while the one in front is lifted; with a leg missing, the nearest
  foothold the body has tested is that of the next working leg forward, and waiting on
  it keeps the one wave running through the gap (the geometry of C1 and eq. 3 holds for
  any leg in front: e points from C_i to that leg's base).
- ``"none"``: no leg; the leg behind a lost one acts as a head (no C rules, X false).

A leg that would see a permanently unloaded "leg in front" (the literal reading of the
sensing, N_i−1 = 0) would wait lifted for ever, and so would every leg behind it: that
reading is not offered.
"""

from __future__ import annotations

import numpy as np

#: Front neighbour code of a leg with none (the head, or ``"none"`` behind a lost leg).
NO_FRONT = -1


def front_neighbours(lost: np.ndarray, mode: str) -> np.ndarray:
    """0-based index of each leg's leg in front, `NO_FRONT` where it has none, for the
    lost-leg mask ``lost`` (..., n) bool (legs along the last axis: one robot, or one
    row per recorded sample) and ``mode`` "nearest" or "none". The entry of a lost leg
    itself is that of its own leg in front (it is never read)."""
    legs = np.broadcast_to(np.arange(lost.shape[-1]), lost.shape)
    front = np.full(lost.shape, NO_FRONT)
    if mode == "none":
        front[..., 1:] = np.where(lost[..., :-1], NO_FRONT, legs[..., :-1])
    elif mode == "nearest":
        working = np.where(lost, NO_FRONT, legs)
        front[..., 1:] = np.maximum.accumulate(working, axis=-1)[..., :-1]
    else:
        raise ValueError(f"lost_front_neighbour must be 'nearest' or 'none', not {mode!r}")
    return front


class LostLegs:
    """Which of n legs are lost, and which were lost since the controller last looked.

    ``lost`` (n,) bool; ``front`` (n,) the leg in front of each (`front_neighbours`);
    ``has_front`` (n,) bool, ``front >= 0``; ``front_index`` (n,) ``front`` with 0 where
    there is none (an index that is safe to gather with, its entries then masked). The
    derived arrays change only when a leg is lost, so the controllers read them instead
    of recomputing them at every control step.
    """

    def __init__(self, n_legs: int, lost_from_start: list[int], mode: str) -> None:
        self.mode = mode
        self.lost = np.zeros(n_legs, dtype=bool)
        self.lost[np.asarray(lost_from_start, dtype=np.int64)] = True
        self._new = np.zeros(n_legs, dtype=bool)
        self._none = np.zeros(n_legs, dtype=bool)
        self._none.setflags(write=False)
        self._neighbours()

    def _neighbours(self) -> None:
        self.front = front_neighbours(self.lost, self.mode)
        self.has_front = self.front >= 0
        self.front_index = np.where(self.has_front, self.front, 0)

    def lose(self, legs: list[int]) -> None:
        """Lose the 0-based ``legs`` now; the next `take_new` reports them."""
        idx = np.asarray(legs, dtype=np.int64)
        self._new[idx] |= ~self.lost[idx]
        self.lost[idx] = True
        self._neighbours()

    def take_new(self) -> np.ndarray:
        """(n,) bool of the legs lost since the last call (then forgotten); read-only."""
        if not self._new.any():
            return self._none
        new = self._new.copy()
        self._new[:] = False
        return new
