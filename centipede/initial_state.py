"""The random initial state of the paper's Section 4, drawn from the run's seed.

"All legs start in stance or swing at random, with random foot positions such that
neighbouring legs do not cross" (MODEL.md §8). Decisions where the paper is silent:

- each phase is stance or swing with probability 1/2;
- foot positions x_L,i are uniform over every configuration of the stroke
  [−x_PEP, x_AEP]^N in which the feet keep their head-to-tail order in the world
  (x_C,i + x_L,i > x_C,i+1 + x_L,i+1 on the straight body), drawn by rejection up to
  ``REJECTION_MAX_LEGS`` legs; longer robots (the acceptance rate falls geometrically,
  ≈ 0.84 per neighbour pair, 3e-8 at N = 100) draw the same distribution leg by leg from
  its exact conditionals (`sample_foot_positions_sequential`);
- each leg's natural length is the one its phase commands at x_L (eq. 3), and its
  natural angle puts the foot at x_L: θ = −asin(x_L / l);
- the body is straight and level, lowered until its lowest foot is ``clearance`` above
  the ground, then left to settle (`centipede.simulation`).

The predetermined gait (`centipede.baseline`) starts instead in the pose its clock
commands at t = 0, the head a uniform random fraction of a cycle in
(`clock_initial_state`): phases, natural angles and lengths are then those its first
control step commands, with no jump (the baseline module says why).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from centipede.baseline import clock_command, clock_cycle
from centipede.config import BaselineConfig, ControllerConfig, RobotConfig
from centipede.controller import Phase, stance_length
from centipede.kinematics import JointCoordinates
from terrains.model import Terrain

#: Candidate foot configurations drawn per rejection round.
_BATCH = 4096
#: Rounds before giving up (the acceptance rate at N = 42 is about 1e-3 per candidate).
_MAX_ROUNDS = 1000
#: Longest robot drawn by rejection (PyBullet's largest); longer ones leg by leg.
REJECTION_MAX_LEGS = 41
#: Grid points of the stroke on which the sequential sampler tabulates its conditionals.
_GRID = 4097


@dataclass(frozen=True)
class InitialState:
    """phase (n,), x_l (n,) m, natural_length (n,) m, pose: joint positions (SI);
    ``clock_start``: the predetermined gait's head cycle at t = 0 (cycles in [0, 1)),
    None for the reflex law, which has no clock."""

    phase: np.ndarray
    x_l: np.ndarray
    natural_length: np.ndarray
    pose: JointCoordinates
    clock_start: float | None = None


def sample_foot_positions(
    rng: np.random.Generator, n_legs: int, x_pep: float, x_aep: float, spacing: float
) -> np.ndarray:
    """Uniform x_L over the stroke such that no foot passes its neighbour (m)."""
    for _ in range(_MAX_ROUNDS):
        cand = rng.uniform(-x_pep, x_aep, size=(_BATCH, n_legs))
        ok = np.all(cand[:, 1:] < cand[:, :-1] + spacing, axis=1)
        if ok.any():
            return cand[np.argmax(ok)]
    raise RuntimeError(
        f"no non-crossing foot configuration found for {n_legs} legs after "
        f"{_MAX_ROUNDS * _BATCH} draws"
    )


def sample_foot_positions_sequential(
    rng: np.random.Generator, n_legs: int, x_pep: float, x_aep: float, spacing: float
) -> np.ndarray:
    """The distribution of `sample_foot_positions` (uniform over the non-crossing
    configurations), drawn head to tail from its exact conditionals (m).

    With V_N ≡ 1 and V_k(x) = ∫ V_{k+1}(y) dy over y ∈ [−x_PEP, min(x_AEP, x + spacing)]
    (the volume of the legs behind leg k given its foot at x), x_1 has density ∝ V_1 and
    x_{k+1} given x_k has density ∝ V_{k+1} on [−x_PEP, min(x_AEP, x_k + spacing)].
    The V_k are tabulated on a grid of the stroke (trapezoidal integrals, each scaled to a
    maximum of 1) and sampled by inverse interpolation of their cumulative integrals."""
    grid, cumulatives = _conditionals(n_legs, x_pep, x_aep, spacing)
    x = np.empty(n_legs)
    upper = x_aep
    for k in range(n_legs):
        cumulative = cumulatives[k]
        total = np.interp(upper, grid, cumulative)
        x[k] = np.interp(rng.uniform(0.0, total), cumulative, grid)
        upper = min(x_aep, x[k] + spacing)
    return x


def sample_foot_positions_many(
    rng: np.random.Generator, count: int, n_legs: int, x_pep: float, x_aep: float, spacing: float
) -> np.ndarray:
    """``count`` independent draws of `sample_foot_positions_sequential` at once, leg by
    leg over all draws (count, n_legs) m: the null of the order parameter
    (`centipede.analysis.order`) needs thousands."""
    grid, cumulatives = _conditionals(n_legs, x_pep, x_aep, spacing)
    x = np.empty((count, n_legs))
    upper = np.full(count, x_aep)
    for k in range(n_legs):
        cumulative = cumulatives[k]
        total = np.interp(upper, grid, cumulative)
        x[:, k] = np.interp(rng.uniform(0.0, total), cumulative, grid)
        upper = np.minimum(x_aep, x[:, k] + spacing)
    return x


def _conditionals(
    n_legs: int, x_pep: float, x_aep: float, spacing: float
) -> tuple[np.ndarray, list[np.ndarray]]:
    """The stroke grid and, per leg head to tail, the cumulative integral of its V_k
    (see `sample_foot_positions_sequential`)."""
    grid = np.linspace(-x_pep, x_aep, _GRID)
    h = grid[1] - grid[0]
    volumes = [np.ones(_GRID)]
    for _ in range(n_legs - 1):
        v = volumes[-1]
        cumulative = np.concatenate(([0.0], np.cumsum(0.5 * h * (v[1:] + v[:-1]))))
        nxt = np.interp(np.minimum(grid + spacing, x_aep), grid, cumulative)
        volumes.append(nxt / nxt.max())
    volumes.reverse()  # volumes[k]: density of leg k's foot
    cumulatives = [np.concatenate(([0.0], np.cumsum(0.5 * h * (v[1:] + v[:-1])))) for v in volumes]
    return grid, cumulatives


def random_initial_state(
    robot: RobotConfig,
    ctrl: ControllerConfig,
    terrain: Terrain,
    rng: np.random.Generator,
    clearance: float,
) -> InitialState:
    n = robot.n_legs
    phase = rng.integers(0, 2, size=n).astype(np.int8)
    seg = robot.t_to_c + robot.c_to_t
    sampler = sample_foot_positions if n <= REJECTION_MAX_LEGS else sample_foot_positions_sequential
    x_l = sampler(rng, n, ctrl.x_pep, ctrl.x_aep, seg)
    length = np.where(phase == Phase.STANCE, stance_length(ctrl, x_l), ctrl.l_bar)
    length = np.clip(length, robot.leg_length_min, robot.leg_length_max)
    hip = -np.arcsin(x_l / length)
    return _standing(robot, terrain, clearance, phase, x_l, length, hip)


def clock_initial_state(
    robot: RobotConfig,
    ctrl: BaselineConfig,
    terrain: Terrain,
    rng: np.random.Generator,
    clearance: float,
) -> InitialState:
    """The pose the predetermined gait's clock commands at t = 0, the head a uniform
    random fraction of its cycle in (drawn from ``rng``): each leg's phase, natural
    angle and natural length are the clock's, its foot where that angle and length put
    it (x_L = −l·sin θ), and the body placed as for the random state."""
    start = float(rng.uniform(0.0, 1.0))
    clock = clock_command(
        ctrl,
        clock_cycle(ctrl, robot.n_legs, 0.0, start),
        (robot.leg_length_min, robot.leg_length_max),
    )
    phase = np.where(clock.stance, Phase.STANCE, Phase.SWING).astype(np.int8)
    x_l = -clock.length * np.sin(clock.angle)
    state = _standing(robot, terrain, clearance, phase, x_l, clock.length, clock.angle)
    return replace(state, clock_start=start)


def _standing(
    robot: RobotConfig,
    terrain: Terrain,
    clearance: float,
    phase: np.ndarray,
    x_l: np.ndarray,
    length: np.ndarray,
    hip: np.ndarray,
) -> InitialState:
    """Legs at ``hip`` (rad) and ``length`` (m), feet at ``x_L`` (m) from their bases, on
    a straight, level body whose lowest foot is ``clearance`` (m) above the ground."""
    n = robot.n_legs
    seg = robot.t_to_c + robot.c_to_t
    # straight, level body with T_1 at x = 0: C_i at x = −t_to_c − (i−1)·seg
    x_c = -robot.t_to_c - seg * np.arange(n)
    depth = np.sqrt(length**2 - x_l**2)  # foot centre below C_i
    ground = terrain.height_at(x_c + x_l)
    solid = np.isfinite(ground)
    if not solid.any():
        raise ValueError("no ground under any foot at the start position")
    root_z = float(np.max(ground[solid] + robot.foot_radius + depth[solid])) + clearance
    pose = JointCoordinates(
        root=np.array([0.0, root_z, 0.0]), pitch=np.zeros(n - 1), hip=hip, leg=length
    )
    return InitialState(phase=phase, x_l=x_l, natural_length=length, pose=pose)
