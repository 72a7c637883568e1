"""A predetermined gait: the baseline the reflex law is compared with.

Every leg cycles on a clock, the kind of gait earlier centipede robots used: leg i
(1 = head) is at phase φ_i(t) = (t / T − (i − 1)·lag) mod 1 of its cycle; in stance for
φ < D, its natural angle sweeps at constant rate from the anterior stroke limit to the
posterior one (θ_AEP = −asin(x_AEP / L̄) to θ_PEP = asin(x_PEP / L̄)), and in swing it
returns. Contact is never read. Leg lengths follow eq. (3) as for the reflex law
(stance line at the commanded stroke position, swing at L̄), so the two controllers
differ in what decides a leg's phase — a clock, or the ground — and nothing else.

Pure numpy, like `centipede.controller`: a sensor snapshot (only its time is read) in,
commands out. A lost leg (`centipede.leg_loss`) leaves the clock: held lifted (P = 1),
retracted to the shortest leg, its natural angle prescribed at 0 (straight down).

Where the clock starts (a decision; the paper has no predetermined gait): at t = 0 the
head is ``start`` cycles into its cycle, a number the run draws from its seed
(`centipede.initial_state.clock_initial_state`), and the robot starts in the pose the
clock commands then. The random initial state of the reflex law (MODEL.md §8) would put
each leg anywhere in its stroke, and the clock would then move every natural angle to
its own at the first control step, by up to the whole stroke (1.22 rad) in 1 ms: on
MuJoCo that jump pressed a foot 0.3 mm into the ground at t = 2 ms on seeds 0, 5 and 7
of every study grid, so a tenth of the baseline's runs ended before it took a step. A
clock gait has one free number, its phase; drawing it keeps the seeds distinct (where
the obstacle meets the cycle) without a jump.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from centipede.config import BaselineConfig
from centipede.controller import (
    CLOCK,
    LOST,
    ControlOutput,
    Phase,
    SensorSnapshot,
    Transitions,
    stance_length,
)
from centipede.leg_loss import LostLegs


@dataclass(frozen=True)
class ClockCommand:
    """What the clock commands every leg at one instant: ``stance`` (n,) bool, the
    natural ``angle`` (n,) rad, its rate ``omega`` (n,) rad/s and the natural ``length``
    (n,) m (eq. 3, clipped to the leg's range)."""

    stance: np.ndarray
    angle: np.ndarray
    omega: np.ndarray
    length: np.ndarray


def stroke_angles(cfg: BaselineConfig) -> tuple[float, float]:
    """θ_AEP = −asin(x_AEP / L̄) and θ_PEP = asin(x_PEP / L̄) (rad): the natural angles
    at which the clock turns a leg from stance to swing and back."""
    return float(-np.arcsin(cfg.x_aep / cfg.l_bar)), float(np.arcsin(cfg.x_pep / cfg.l_bar))


def clock_command(
    cfg: BaselineConfig, cycle: np.ndarray, length_range: tuple[float, float]
) -> ClockCommand:
    """The clock's command to legs at ``cycle`` (n,) cycles into their cycles (in
    [0, 1)): stance for the first ``duty_factor`` of it, the natural angle swept at a
    constant rate from θ_AEP to θ_PEP and back. Shared by the gait and by the initial
    state it starts in, so the first step commands the pose the robot stands in."""
    theta_aep, theta_pep = stroke_angles(cfg)
    stance = cycle < cfg.duty_factor
    sweep = theta_pep - theta_aep
    t_stance, t_swing = cfg.duty_factor * cfg.period, (1.0 - cfg.duty_factor) * cfg.period
    angle = np.where(
        stance,
        theta_aep + sweep * cycle / cfg.duty_factor,
        theta_pep - sweep * (cycle - cfg.duty_factor) / (1.0 - cfg.duty_factor),
    )
    omega = np.where(stance, sweep / t_stance, -sweep / t_swing)
    x_cmd = -cfg.l_bar * np.sin(angle)
    length = np.clip(np.where(stance, stance_length(cfg, x_cmd), cfg.l_bar), *length_range)
    return ClockCommand(stance=stance, angle=angle, omega=omega, length=length)


def clock_cycle(cfg: BaselineConfig, n_legs: int, t: float, start: float = 0.0) -> np.ndarray:
    """Where each leg is in its cycle at time ``t`` (s), in [0, 1): the head ``start``
    cycles in at t = 0, each leg ``phase_lag`` behind the one in front."""
    return ((t / cfg.period + start) - np.arange(n_legs) * cfg.phase_lag) % 1.0


class PredeterminedGait:
    """A clock-driven gait for n legs (see the module docstring); ``start`` is the
    head's cycle at t = 0."""

    def __init__(
        self,
        cfg: BaselineConfig,
        n_legs: int,
        leg_length_min: float,
        leg_length_max: float,
        lost: LostLegs | None = None,
        start: float = 0.0,
    ) -> None:
        self.cfg = cfg
        self.lost = lost if lost is not None else LostLegs(n_legs, [], cfg.lost_front_neighbour)
        self.n_legs = n_legs
        self.start = start
        self.length_range = (leg_length_min, leg_length_max)
        self.theta_aep, self.theta_pep = stroke_angles(cfg)
        self._phase = self._phases(0.0)

    @property
    def phase(self) -> np.ndarray:
        return self._phase.copy()

    def _cycle(self, t: float) -> np.ndarray:
        return clock_cycle(self.cfg, self.n_legs, t, self.start)

    def _phases(self, t: float) -> np.ndarray:
        stance = (self._cycle(t) < self.cfg.duty_factor) & ~self.lost.lost
        return np.where(stance, Phase.STANCE, Phase.SWING).astype(np.int8)

    def step(self, s: SensorSnapshot) -> ControlOutput:
        lost, new_lost = self.lost.lost, self.lost.take_new()
        clock = clock_command(self.cfg, self._cycle(s.t), self.length_range)
        stance = clock.stance & ~lost
        angle, omega, length = clock.angle, clock.omega, clock.length
        angle[lost], omega[lost], length[lost] = 0.0, 0.0, self.length_range[0]
        new_phase = np.where(stance, Phase.STANCE, Phase.SWING).astype(np.int8)
        changed = np.flatnonzero((new_phase != self._phase) | new_lost)
        transitions = Transitions(
            leg=changed,
            from_phase=self._phase[changed].copy(),
            to_phase=new_phase[changed].copy(),
            rule=np.where(new_lost[changed], LOST, CLOCK).astype(np.int8),
        )
        self._phase = new_phase
        return ControlOutput(
            phase=new_phase.copy(),
            wait=np.zeros(self.n_legs, dtype=bool),
            angular_velocity=omega,
            length=length,
            transitions=transitions,
            natural_angle=angle,
        )
