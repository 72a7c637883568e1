"""The decentralised reflex controller of the paper (MODEL.md §4–§6), all legs at once.

Pure numpy: a sensor snapshot in, per-leg commands out. It knows nothing of the physics
engine, so it is tested with hand-made snapshots and could drive another simulator.

Per leg i (1 = head) the state is the phase P_i (0 stance, 1 swing, 2 following the
contact point). Each control step:

1. transitions, at most one per leg (MODEL.md §6 "Decision (priority)"):
   stance:  A1 (x_L < −x_PEP) or B1 (x_L < x_lost ∧ N < N_contact)       → swing
   swing:   A2 (x_L > x_AEP) or B2 (x_L > x_get ∧ N > N_contact)        → stance
            else C1 (front leg stands ∧ my foot has passed its foot)     → follow
   follow:  C3 (N > N_contact)                                          → stance
            else C2 (front leg lifted, N_{i−1} < N_contact)              → swing
   When both rules of a pair hold, the stroke-limit rule (A) is the one reported.
   The head leg has no leg in front: no C rules, and its wait flag X is false.
   Lost legs (`centipede.leg_loss`) take no rule and are held lifted; a leg behind
   one takes the leg `LostLegs.front` names as its leg in front.
2. commands for the (new) phase, eq. (1)–(3):
   angular velocity  +V_stance | −V_swing (0 if X) | +V_landing   (positive kicks back)
   natural length    stance: L̄ + β·sin(π·(x_L + x_PEP)/(x_AEP + x_PEP))
                     swing:  L̄
                     follow: ((r_L,i−1 − r_C,i)·e) / cos φ_i       (inverse kinematics)
   every length clamped to the leg's physical range.

Decision on the sign of β (MODEL.md §5 "Open"): the printed `L̄ − β sin(…)` with β > 0
makes the stance leg *shorter* than the swing leg at mid-stroke, so the swing foot would
sweep below the stance feet, against the text ("the swing leg is lifted while it swings
forward, the stance leg is pressed to the ground while it kicks back"). We use
`L̄ + β sin(…)` with β ≥ 0: the stance foot is pressed β deeper than the swing arc at
mid-stroke (the printed formula with β < 0). The sine's argument is clamped to [0, π]
so a stance foot that overshoots a stroke limit is never commanded above the swing arc.

Decision on the follow length (MODEL.md §5 guard of cos φ → 0): φ_i is the angle at C_i
between e (toward C_i−1) and the leg; the commanded length puts my foot's projection on
the body axis at the projection of the front foot. |cos φ| is floored at
``cos_phi_min`` (keeping its sign), then the length is clamped, so a leg perpendicular
to the body is commanded to the longest leg, not to infinity.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from centipede.config import ControllerConfig
from centipede.leg_loss import LostLegs


def stance_length(cfg: ControllerConfig, x_l: np.ndarray) -> np.ndarray:
    """Eq. (3), stance line, with our sign of β: L̄ + β·sin(π·(x_L + x_PEP)/(x_AEP + x_PEP))
    (m), the stroke fraction clamped to [0, 1]. Not yet clamped to the leg's range."""
    stroke = np.minimum(np.maximum((x_l + cfg.x_pep) / (cfg.x_aep + cfg.x_pep), 0.0), 1.0)
    return cfg.l_bar + cfg.beta * np.sin(np.pi * stroke)


class Phase(IntEnum):
    """Leg phase P_i (paper Fig. 5)."""

    STANCE = 0
    SWING = 1
    FOLLOW = 2


_STANCE, _SWING, _FOLLOW = int(Phase.STANCE), int(Phase.SWING), int(Phase.FOLLOW)

#: Transition rules, in the order of their codes (code k ↔ RULES[k]); "clock" is the
#: predetermined gait's (`centipede.baseline`) phase change on its timer.
#: "lost" marks the control step at which a leg was lost mid-run (to P = 1, for good).
RULES: tuple[str, ...] = ("A1", "A2", "B1", "B2", "C1", "C2", "C3", "clock", "lost")
_A1, _A2, _B1, _B2, _C1, _C2, _C3, CLOCK, LOST = range(len(RULES))


@dataclass(frozen=True)
class SensorSnapshot:
    """What the controller sees at one instant. SI units; n legs, head first.

    x_l: (n,) foot x in the frame of its leg base C_i (m).
    normal_force: (n,) N_i, summed normal force on foot L_i (N).
    r_c: (n, 2) world (x, z) of the leg bases C_i (m).
    r_l: (n, 2) world (x, z) of the feet L_i (m).
    t: time (s); only a clock-driven gait reads it.
    """

    x_l: np.ndarray
    normal_force: np.ndarray
    r_c: np.ndarray
    r_l: np.ndarray
    t: float = 0.0


@dataclass(frozen=True)
class Transitions:
    """Phase changes of one control step, one entry per leg that changed.

    leg: (k,) 0-based leg index; from_phase, to_phase: (k,) phases; rule: (k,) rule
    codes into RULES.
    """

    leg: np.ndarray
    from_phase: np.ndarray
    to_phase: np.ndarray
    rule: np.ndarray

    def rule_names(self) -> list[str]:
        return [RULES[r] for r in self.rule]


@dataclass(frozen=True)
class ControlOutput:
    """Commands and state after one control step; (n,) arrays, SI.

    phase: the phase each leg is in now. wait: the wait flag X of eq. (2).
    angular_velocity: target angular velocity of the leg-base natural angle (rad/s,
    positive kicks backwards). length: target natural length of the leg (m).
    natural_angle: None, or the natural angle (rad) to set now before the angular
    velocity integrates on (a clock-driven gait prescribes its legs' angles).
    """

    phase: np.ndarray
    wait: np.ndarray
    angular_velocity: np.ndarray
    length: np.ndarray
    transitions: Transitions
    natural_angle: np.ndarray | None = None


class ReflexController:
    """The paper's control law for n legs. Its only state is the phase of each leg
    (and which legs are lost, `centipede.leg_loss.LostLegs`).

    The config's ``use_wait``, ``use_following`` and ``use_contact_rules`` switch the
    wait X, the C rules and the B rules off for the ablation studies.
    """

    def __init__(
        self,
        cfg: ControllerConfig,
        n_legs: int,
        leg_length_min: float,
        leg_length_max: float,
        initial_phase: np.ndarray,
        lost: LostLegs | None = None,
    ) -> None:
        if initial_phase.shape != (n_legs,):
            raise ValueError(f"initial_phase has shape {initial_phase.shape}, expected ({n_legs},)")
        self.cfg = cfg
        self.n_legs = n_legs
        self.length_range = (leg_length_min, leg_length_max)
        self.lost = lost if lost is not None else LostLegs(n_legs, [], cfg.lost_front_neighbour)
        self._phase = initial_phase.astype(np.int8).copy()
        self._phase[self.lost.lost] = _SWING
        self._none = np.zeros(n_legs, dtype=bool)
        self._no_rule = np.full(n_legs, -1, dtype=np.int8)
        #: the (read-only, shared) transitions of a control step at which none happens
        none = np.zeros(0, dtype=np.int8)
        none.setflags(write=False)
        leg = np.zeros(0, dtype=np.intp)
        leg.setflags(write=False)
        self._no_transitions = Transitions(leg=leg, from_phase=none, to_phase=none, rule=none)
        #: eq. (1)'s angular velocity of each phase, indexed by its code (rad/s)
        self._phase_omega = np.array([cfg.v_stance, -cfg.v_swing, cfg.v_landing])

    @property
    def phase(self) -> np.ndarray:
        """Current phases (n,), a copy."""
        return self._phase.copy()

    def step(self, s: SensorSnapshot) -> ControlOutput:
        """Apply the transition rules to the snapshot, then compute the commands.

        Written for few, small numpy operations (it runs at every control step):
        per-leg boolean masks, no Python loop over legs. "The leg in front" of leg i is
        ``self.lost.front[i]`` (i − 1 while no leg is lost; none for the head).
        """
        c = self.cfg
        p = self._phase
        x, n_force, r_c, r_l = s.x_l, s.normal_force, s.r_c, s.r_l
        lost, new_lost = self.lost.lost, self.lost.take_new()
        has_front, f = self.lost.has_front, self.lost.front_index
        loaded = n_force > c.n_contact
        unloaded = n_force < c.n_contact
        front_loaded = has_front & loaded[f]
        front_unloaded = has_front & unloaded[f]
        # e: unit vector from C_i toward the base of the leg in front; projections on it
        # of the front foot, (r_L,front − r_C,i)·e, and of my own foot, (r_L,i − r_C,i)·e
        # (legs without a leg in front get an unused e = +x)
        d = r_c[f] - r_c
        d[~has_front] = (1.0, 0.0)
        e = d / np.sqrt(np.einsum("ij,ij->i", d, d))[:, None]
        front_proj = np.einsum("ij,ij->i", r_l[f] - r_c, e)
        passed = has_front & (np.einsum("ij,ij->i", r_l - r_c, e) > front_proj)

        working = ~lost
        stance, swing, follow = (p == _STANCE) & working, (p == _SWING) & working, p == _FOLLOW
        follow &= working
        a1 = stance & (x < -c.x_pep)
        a2 = swing & (x > c.x_aep)
        if c.use_contact_rules:
            b1 = stance & (x < c.x_lost) & unloaded
            b2 = swing & (x > c.x_get) & loaded
        else:
            b1 = b2 = self._none
        c3 = follow & loaded
        # the point I follow is gone: its leg lifted, or lost with no leg in front left
        c2 = follow & ~c3 & (front_unloaded | ~has_front)
        if c.use_following:
            c1 = swing & ~(a2 | b2) & front_loaded & passed
        else:
            c1 = self._none

        to_swing = a1 | b1 | c2 | new_lost
        to_stance = a2 | b2 | c3
        if (to_swing | to_stance | c1).any():
            rule = self._no_rule.copy()
            rule[b1] = _B1
            rule[a1] = _A1
            rule[b2] = _B2
            rule[a2] = _A2
            rule[c1] = _C1
            rule[c2] = _C2
            rule[c3] = _C3
            rule[new_lost] = LOST
            changed = (rule >= 0).nonzero()[0]
            new_phase = p.copy()
            new_phase[to_swing] = _SWING
            new_phase[to_stance] = _STANCE
            new_phase[c1] = _FOLLOW
            transitions = Transitions(
                leg=changed, from_phase=p[changed], to_phase=new_phase[changed], rule=rule[changed]
            )
        else:  # most control steps: no leg changes phase
            new_phase, transitions = p, self._no_transitions
        self._phase = new_phase

        wait = front_unloaded & (x > c.x_wait) & working if c.use_wait else self._none
        omega = self._omega(new_phase, wait)
        length = self._lengths(new_phase, s, e, front_proj)
        omega[lost] = 0.0
        length[lost] = self.length_range[0]
        return ControlOutput(
            phase=new_phase.copy(),
            wait=wait,
            angular_velocity=omega,
            length=length,
            transitions=transitions,
        )

    def _omega(self, phase: np.ndarray, wait: np.ndarray) -> np.ndarray:
        """Eq. (1): target angular velocities (rad/s) for the phases and wait flags (a
        waiting leg holds still only in swing)."""
        omega = self._phase_omega[phase]
        omega[wait & (phase == _SWING)] = 0.0
        return omega

    def _lengths(
        self, phase: np.ndarray, s: SensorSnapshot, e: np.ndarray, front_proj: np.ndarray
    ) -> np.ndarray:
        """Target natural lengths, eq. (3) with our sign of β, clamped (m). ``e`` and
        ``front_proj`` (n,) are each leg's geometry toward its leg in front (only legs
        with one follow)."""
        c = self.cfg
        length = np.where(phase == _STANCE, stance_length(c, s.x_l), c.l_bar)
        follow = (phase == _FOLLOW).nonzero()[0]
        if follow.size:
            leg_vec = s.r_l[follow] - s.r_c[follow]
            # |leg_vec| as np.linalg.norm computes it (the same bits), without its overhead
            norm = np.sqrt(np.add.reduce(leg_vec * leg_vec, axis=1))
            cos_phi = np.einsum("ij,ij->i", leg_vec, e[follow]) / norm
            guarded = np.where(cos_phi >= 0.0, 1.0, -1.0) * np.maximum(
                np.abs(cos_phi), c.cos_phi_min
            )
            length[follow] = front_proj[follow] / guarded
        return np.minimum(np.maximum(length, self.length_range[0]), self.length_range[1])
