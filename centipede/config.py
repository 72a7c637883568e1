"""Typed configuration of a run: the schemas Hydra validates types against, and the
range checks done once, at the door, before anything is simulated.

All values are SI (m, kg, s, N, rad). Each default carries the reason it was chosen;
MODEL.md §2 leaves these to us ("plausible centipede-scale values").

Scale of the default robot: 20 segments of 4 mm (Table 1) make an 80 mm body, the size
of a *Scolopendra* of a few grams. Masses are split 60 mg at each leg base C, 30 mg at
each pitch joint T and 20 mg in each foot: 2.2 g in all. The default gait keeps about 6
legs down, each carrying ≈ 3.7 mN, nine times the paper's contact threshold
N_contact = 0.4 mN: contact is sensed with a margin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, is_dataclass
from typing import Any, Optional

import numpy as np
from hydra.core.config_store import ConfigStore

from centipede.errors import ConfigError
from terrains.config import (
    BumpsConfig,
    GapsConfig,
    PatchConfig,
    ProfileConfig,
    ScaffoldConfig,
    TerrainConfig,
)
from terrains.profile import field_at, read_profile
from terrains.scenarios import validate_terrain

#: PyBullet sizes its shared-memory state commands by MAX_DEGREE_OF_FREEDOM = 128:
#: measured with this robot, 42 legs (128 joints) make getJointStates and
#: getLinkStates fail.
ENGINE_MAX_DOF = 128
#: The longest robot PyBullet runs (measured): 39 legs (119 joints) walk; from 40 legs
#: (122 joints) its mass matrix reports a fastest mode amplified ≈ 118× per 0.2 ms step
#: (94× at 0.16 ms: no shorter step helps), and run unchecked the robot flips over
#: during the 0.2 s settling. 40 and 41 legs stay below ENGINE_MAX_DOF but do not run.
PYBULLET_MAX_LEGS = 39


@dataclass
class LegLossEvent:
    """A leg lost mid-run (``robot.leg_loss_events``): at the first control step at or
    after ``t`` (s, from the controller's start), leg ``leg`` (1 = head, the paper's
    numbering) is lost as the legs of ``robot.lost_legs`` are (`centipede.leg_loss`)."""

    t: float = 0.0
    leg: int = 1


@dataclass
class RobotConfig:
    """Mechanical model of MODEL.md §2 (paper Fig. 4, Table 1), and its perturbations:
    lost legs and a stiffness profile along the body."""

    #: Number of legs (= body segments). Default 20, a mid-sized centipede.
    n_legs: int = 20
    #: |r_T,i − r_C,i| (m). Table 1.
    t_to_c: float = 2.0e-3
    #: |r_C,i − r_T,i+1| (m). Table 1.
    c_to_t: float = 2.0e-3
    #: Point mass at each leg base C_i (kg). 60 mg: the bulk of a segment.
    mass_c: float = 6.0e-5
    #: Point mass at each pitch joint T_i (kg). 30 mg: the intersegmental membrane region.
    mass_t: float = 3.0e-5
    #: Point mass of each foot L_i (kg). 20 mg: a leg (pair) is ≈ 1 % of the body mass.
    mass_foot: float = 2.0e-5
    #: Collision radius of the body points T_i, C_i (m). Half a segment's height.
    body_radius: float = 0.5e-3
    #: Collision radius of a foot (m). A tarsus claw is a fraction of a millimetre.
    foot_radius: float = 0.3e-3
    #: Shortest physical leg (m); every commanded length is clamped to it (MODEL.md §5).
    leg_length_min: float = 4.0e-3
    #: Longest physical leg (m). Room for the P=2 inverse kinematics (≈ 9.7 mm at most).
    leg_length_max: float = 11.0e-3
    #: Physical range of the leg-base angle either side of the body normal (rad); the
    #: natural angle is clamped to it. 1.0 rad ≈ 57°, beyond the 35° the stroke needs.
    hip_angle_limit: float = 1.0
    #: Linear RTS stiffness of a leg (N/m). 7 N/m: a support leg's ≈ 3.7 mN compress it
    #: by ≈ 0.5 mm (6 % of its length), so ≈ 6 legs share the load on flat ground and the
    #: swing foot keeps ≈ 1 mm of clearance (β − sag). Softer legs (5 N/m) put 8 legs down
    #: but sag into the swing clearance (gaps and bumps then trap the feet); stiffer ones
    #: (20 N/m) bounce at the start.
    leg_stiffness: float = 7.0
    #: Linear damper of a leg (N·s/m). With ≈ 6 legs down the body's vertical mode is
    #: damped at ζ ≈ 0.8 (6c vs 2√(6k·M)); c·dt/m_foot = 0.8 keeps the explicit step stable.
    leg_damping: float = 8.0e-2
    #: Rotational RTS stiffness at the leg base (N·m/rad). A 2 mN friction force on an
    #: 8 mm leg (16 µN·m) deflects it by 0.02 rad.
    hip_stiffness: float = 8.0e-4
    #: Rotational damper at the leg base (N·m·s/rad). Over-damps the swinging leg
    #: (c/(2√(k·m_foot·L̄²)) ≈ 0.2 ... 1.2 over the leg's modes) while keeping the explicit
    #: step stable (c·dt / I_eff ≈ 0.55 at the default dt).
    hip_damping: float = 3.0e-7
    #: Pitch torsional spring at each inner T (N·m/rad). Half the body (10 segments,
    #: 10 mN at ≈ 20 mm) bends it by ≈ 0.2 rad: flexible, like a centipede trunk.
    body_stiffness: float = 1.0e-3
    #: Pitch torsional damper at each inner T (N·m·s/rad). ζ ≈ 0.27 for the fastest
    #: bending mode (ω ≈ 5500 rad/s, reduced inertia ≈ 3e-11 kg·m²): higher would make
    #: the explicit step unstable (c·dt / I_eff must stay below ≈ 1).
    body_damping: float = 1.0e-7
    #: Foot–ground Coulomb friction coefficient. Claws grip: 1.0.
    foot_friction: float = 1.0
    #: Body–ground friction coefficient (only acts if the body touches the ground).
    body_friction: float = 0.5
    #: Legs lost from the start (1 = head, the paper's numbering, as in every recorded
    #: table). A lost leg's foot is inert: its collisions are off in the engine, it is
    #: retracted to ``leg_length_min`` and its leg-base spring held where it is; the
    #: controller skips it (``controller.lost_front_neighbour``). Empty: every leg works.
    lost_legs: list[int] = field(default_factory=list)
    #: Legs lost during the run, each at its time (`LegLossEvent`); e.g.
    #: ``robot.leg_loss_events='[{t: 2.0, leg: 10}]'``.
    leg_loss_events: list[LegLossEvent] = field(default_factory=list)
    #: Scale factor of the pitch spring at each inner joint T_2 … T_N (n_legs − 1
    #: values, head first): joint T_j gets ``body_stiffness × profile[j − 2]``. Empty:
    #: 1 everywhere. The stiffest joint is bounded by the engine's step
    #: (`BODY_STIFFNESS_STEP_LIMIT`).
    body_stiffness_profile: list[float] = field(default_factory=list)
    #: Scale factor of the pitch damper at each inner joint, as the stiffness profile.
    body_damping_profile: list[float] = field(default_factory=list)


@dataclass
class ControllerConfig:
    """The reflex law of MODEL.md §5–§6 with Table 1's constants (``controller=reflex``)
    and its ablations, each switching one mechanism off."""

    #: Name of the variant (the config group option).
    name: str = "reflex"
    #: V_stance (rad/s), Table 1.
    v_stance: float = 5.0
    #: V_swing (rad/s), Table 1.
    v_swing: float = 5.0
    #: V_landing (rad/s), Table 1.
    v_landing: float = 15.0
    #: x_AEP (m), anterior stroke limit, Table 1.
    x_aep: float = 4.6e-3
    #: x_PEP (m), posterior stroke limit, Table 1.
    x_pep: float = 4.6e-3
    #: N_contact (N), the contact threshold, Table 1.
    n_contact: float = 4.0e-4
    #: x_wait (m), Table 1; must lie in (−x_PEP, x_AEP).
    x_wait: float = 1.38e-3
    #: x_get (m), Table 1; must be below x_AEP.
    x_get: float = 0.0
    #: x_lost (m), Table 1; must be above −x_PEP.
    x_lost: float = 1.38e-3
    #: L̄, nominal (swing) natural length of a leg (m). 8 mm puts the stroke ends at
    #: ±35° from the normal (asin(4.6/8)), a centipede-like leg angle.
    l_bar: float = 8.0e-3
    #: β, stroke modulation of the stance length (m). The stance foot is pressed
    #: β = 1.5 mm deeper than the swing arc at mid-stroke (sign: MODEL.md §5, see
    #: `centipede.controller`), three times the ≈ 0.5 mm load sag of a support leg, so
    #: the swing foot clears the ground by ≈ 1 mm: enough to step onto 1 mm blocks
    #: (measured; with β = 1 mm the robot stalls at 0.5 mm blocks and 2 mm cracks).
    beta: float = 1.5e-3
    #: Guard of the P=2 inverse kinematics: |cos φ| is floored at this value so the
    #: commanded length stays finite when the leg turns perpendicular to the body.
    cos_phi_min: float = 0.1
    #: The wait of eq. (2): False makes X never hold (``controller=no_wait``).
    use_wait: bool = True
    #: The C rules, following the contact point (``controller=no_following``).
    use_following: bool = True
    #: The B rules, contact gained or lost (``controller=no_contact_rules``: the stroke
    #: limits A1, A2 alone end stance and swing).
    use_contact_rules: bool = True
    #: The leg a leg behind a lost one takes as its "leg in front" (the C rules and the
    #: wait X): "nearest", the nearest working leg in front (the footholds the body has
    #: already tested, docs/model_decisions.md), or "none", no leg (it acts as a head).
    lost_front_neighbour: str = "nearest"


@dataclass
class BaselineConfig(ControllerConfig):
    """A predetermined gait (``controller=baseline``), the kind earlier centipede robots
    used: every leg cycles between the stroke limits on a clock, each a fixed fraction
    of a cycle behind the leg in front, ignoring contact. It shares Table 1's stroke
    (x_AEP, x_PEP), speeds and the leg lengths of eq. (3) with the reflex law.

    Defaults: stance sweeps the full stroke (2·asin(4.6/8) = 1.22 rad) at V_stance and
    swing returns at V_swing: 0.245 s each, so a 0.49 s period at duty factor 0.5; the
    lag of 0.225 cycles puts 19 × 0.225 ≈ 4.3 retrograde waves on a 20-leg body, the
    wave number the reflex law settles to on flat ground.
    """

    name: str = "baseline"
    #: Duration of one step cycle (s).
    period: float = 0.49
    #: Fraction of the cycle in stance.
    duty_factor: float = 0.5
    #: Phase lag of each leg behind the one in front (cycles; in (0, ½): retrograde).
    phase_lag: float = 0.225


@dataclass
class SimConfig:
    """Time line, control and recording rates, and the checks of a run, whatever the
    engine (the physics step and the engine's own settings are in `PybulletConfig` /
    `MujocoConfig`)."""

    #: Simulated time (s). 20 s is Section 4's time scale of gait convergence.
    duration: float = 20.0
    #: Control step (s). 1 ms: legs move 5 mrad per step at V_stance.
    control_dt: float = 1.0e-3
    #: Recording interval (s). 10 ms (100 Hz): ≥ 20 samples per swing.
    record_dt: float = 1.0e-2
    #: Gravitational acceleration (m/s²).
    gravity: float = 9.81
    #: Velocity clamp of the sliding joints (root x, z and the legs; m/s). Bullet's
    #: default clamp is 100 engine units (0.1 m/s at our scale), which a falling body
    #: exceeds; raised far above any physical speed (walking is ≈ 0.05 m/s), and
    #: reaching it is reported as a divergence.
    max_linear_joint_velocity: float = 10.0
    #: Velocity clamp of the rotating joints (rad/s); V_landing is 15 rad/s.
    max_angular_joint_velocity: float = 1000.0
    #: Feet deeper than this in the ground mean the contact solver failed (m).
    max_penetration: float = 0.3e-3
    #: Gap between the lowest foot and the ground when the robot is placed (m).
    initial_clearance: float = 1.0e-5
    #: Time the placed robot stands with its controller frozen before t = 0 (s). The
    #: slowest support mode (body on ≈ 10 legs, ω ≈ 220 rad/s, ζ ≈ 0.1) decays by e⁻⁴
    #: in 0.2 s.
    settle_time: float = 0.2


@dataclass
class PybulletConfig:
    """PyBullet's settings (``engine=pybullet``, the default and the reference of the
    behavioural suite; `centipede.engine.pybullet_world`)."""

    #: Engine name (the config group option).
    name: str = "pybullet"
    #: Physics step (s). Limited by the explicit springs: the stiffest mode (body
    #: pitch chain, ≈ 5500 rad/s) needs ω·dt < 2 and the fastest damper c·dt/m < 2;
    #: 0.2 ms gives a spectral radius of 1 (checked when a world is built).
    physics_dt: float = 2.0e-4
    #: Constraint solver iterations per step. Bullet's default.
    solver_iterations: int = 50
    #: Contact breaking threshold (m). Bullet's default 0.02 (engine units) is 20 µm at
    #: our mm scale; we keep a value well below the foot radius.
    contact_breaking_threshold: float = 2.0e-5


@dataclass
class MujocoConfig:
    """MuJoCo's settings (``engine=mujoco``; `centipede.engine.mujoco_world`). Every
    spring is a native MuJoCo element; dampers are integrated implicitly."""

    #: Engine name (the config group option).
    name: str = "mujoco"
    #: Physics step (s). MuJoCo integrates the dampers implicitly, so only the
    #: springs bound its stability (up to ≈ 0.6 ms for the default robot, checked when a
    #: world is built) — but not its accuracy: at 0.5 ms a foot's damper acts within one
    #: step (c·dt/m = 2) and the gait shifts (step period −31 %, stride −31 %); 0.25 ms
    #: agrees with 0.125 ms within the seed-to-seed spread (docs/engines.md).
    physics_dt: float = 2.5e-4
    #: "implicitfast": joint and actuator damping implicit, Coriolis terms explicit
    #: (MuJoCo's recommended integrator; the dampers here are far stiffer than the
    #: Coriolis terms). "euler" (damping implicit too) and "implicit" are accepted.
    integrator: str = "implicitfast"
    #: Constraint solver: "newton" converges in a few iterations on ≤ 20 contacts.
    solver: str = "newton"
    #: Friction cone: "elliptic", so that ``impratio`` can stiffen friction (MuJoCo
    #: applies it to elliptic cones); for motion in the x–z plane both cones are exact.
    cone: str = "elliptic"
    #: Constraint Jacobian storage: "auto" lets MuJoCo choose (sparse from 60 DOFs).
    jacobian: str = "auto"
    #: Where MuJoCo's kinematic tree is rooted: "head" (the chain as drawn, the tree the
    #: scenario suite was validated with) or "middle" (the middle segment: the same
    #: mechanism with half-length branches, so a sparser mass matrix: the walking loop
    #: 1.3–1.4× faster at 41 legs, 2.3–2.6× at 100, no faster at 20). Both integrate the same
    #: equations of motion, but a first-order step is linear in its own coordinates, so
    #: they differ by the order of the integration error — enough to flip 8 of the 37
    #: seed-specific MuJoCo scenario tests, so "middle" is not the default
    #: (docs/engines.md).
    tree_root: str = "head"
    #: Ratio of frictional to normal constraint impedance (MuJoCo's ``impratio``, with
    #: elliptic cones). MuJoCo's friction is soft: a foot held against the edge of a
    #: gap by its leg creeps down the wall at impratio 1, and the robot stalls in 4 mm
    #: gaps on 3 of 8 seeds (PyBullet's hard friction: 0 of 8). At 10, friction is ten
    #: times stiffer than the normal force and those seeds cross (docs/engines.md).
    impratio: float = 10.0
    #: Solver iterations per step (MuJoCo's default).
    iterations: int = 100
    #: Line-search iterations per solver iteration (MuJoCo's default).
    ls_iterations: int = 50
    #: Solver tolerance (MuJoCo's default).
    tolerance: float = 1.0e-8
    #: Soft-contact time constant (s), solref[0]. 1 ms: five physics steps at 0.2 ms
    #: (MuJoCo needs ≥ 2 steps), and a supported foot sinks by ≈ g·(d_max·τ)² ≈ 9 µm,
    #: 3 % of its radius (MuJoCo's default 20 ms would sink it by 3.5 mm).
    contact_timeconst: float = 1.0e-3
    #: Soft-contact damping ratio, solref[1]: critical, no bounce (MuJoCo's default).
    contact_dampratio: float = 1.0
    #: Constraint impedance at zero penetration, solimp[0] (MuJoCo's default).
    contact_dmin: float = 0.9
    #: Constraint impedance at full width, solimp[1] (MuJoCo's default).
    contact_dmax: float = 0.95
    #: Penetration over which the impedance rises from dmin to dmax (m), solimp[2].
    #: MuJoCo's default 1 mm is three foot radii here; 0.1 mm is a third of one.
    contact_width: float = 1.0e-4


@dataclass
class RunConfig:
    """Everything one run needs. The four groups are Hydra config groups."""

    robot: RobotConfig = field(default_factory=RobotConfig)
    #: A `ControllerConfig` (the reflex law or an ablation) or a `BaselineConfig`.
    controller: Any = field(default_factory=ControllerConfig)
    #: One of the scenario schemas of `terrains.config` (each its own dataclass).
    terrain: Any = field(default_factory=TerrainConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    #: The physics engine: a `PybulletConfig` (default) or a `MujocoConfig`. (None in
    #: the schema, so Hydra can put either in; `__post_init__` makes it PyBullet's.)
    engine: Any = None
    #: Seed of every source of randomness in the run.
    seed: int = 0
    #: Write the run's HTML report (report/index.html in the run directory) at the end.
    report: bool = False
    #: Skip the run if its directory already holds a finished one (grids: finish an
    #: interrupted grid by running the same command again with resume=true).
    resume: bool = False
    #: Summary key the task returns as its value, for sweepers that optimise (Optuna);
    #: None: the task returns the whole summary.
    objective: Optional[str] = None
    #: Summary keys a grid's multirun report plots per condition (its study's outcome
    #: metrics, set in conf/experiment/*.yaml); empty: a default set
    #: (`centipede.report.multirun.DEFAULT_METRICS`). Not used by the run itself.
    report_metrics: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        if self.engine is None:
            self.engine = PybulletConfig()


def robot_dof(n_legs: int) -> int:
    """Degrees of freedom of the multibody: 3 planar root joints, N−1 pitch joints
    between segments, and 2 per leg (base rotation, leg length)."""
    return 3 + (n_legs - 1) + 2 * n_legs


def max_legs() -> int:
    """Largest N that runs on PyBullet (`PYBULLET_MAX_LEGS`)."""
    return PYBULLET_MAX_LEGS


#: Choices of ``controller.lost_front_neighbour`` (`centipede.leg_loss`).
LOST_FRONT_NEIGHBOURS = ("nearest", "none")

_MUJOCO_CHOICES = {
    "integrator": ("euler", "implicit", "implicitfast"),
    "solver": ("newton", "cg", "pgs"),
    "cone": ("pyramidal", "elliptic"),
    "jacobian": ("dense", "sparse", "auto"),
    "tree_root": ("head", "middle"),
}


def _check_engine(e: Any) -> None:
    """The engine's own settings (the physics step is checked with the rates)."""
    if isinstance(e, PybulletConfig):
        _positive("engine.contact_breaking_threshold", e.contact_breaking_threshold)
        if not 1 <= e.solver_iterations <= MAX_SOLVER_ITERATIONS:
            raise ConfigError(
                "engine.solver_iterations",
                e.solver_iterations,
                f"an integer in [1, {MAX_SOLVER_ITERATIONS}]",
            )
        return
    for name, choices in _MUJOCO_CHOICES.items():
        if getattr(e, name) not in choices:
            raise ConfigError(f"engine.{name}", getattr(e, name), " | ".join(choices))
    for name in ("iterations", "ls_iterations"):
        if not 1 <= getattr(e, name) <= MAX_SOLVER_ITERATIONS:
            raise ConfigError(
                f"engine.{name}", getattr(e, name), f"an integer in [1, {MAX_SOLVER_ITERATIONS}]"
            )
    for name in (
        "tolerance",
        "contact_timeconst",
        "contact_dampratio",
        "contact_width",
        "impratio",
    ):
        _positive(f"engine.{name}", getattr(e, name))
    if not (0.0 < e.contact_dmin <= e.contact_dmax < 1.0):
        raise ConfigError(
            "engine.contact_dmin",
            (e.contact_dmin, e.contact_dmax),
            "0 < contact_dmin ≤ contact_dmax < 1",
        )
    if e.contact_timeconst < 2.0 * e.physics_dt:
        raise ConfigError(
            "engine.contact_timeconst",
            e.contact_timeconst,
            f"≥ 2·engine.physics_dt = {2.0 * e.physics_dt!r} (MuJoCo would "
            f"silently raise it to that)",
        )


#: Robot sizes that run, per engine: (smallest, largest) n_legs. PyBullet, measured on
#: seeds 0–2 over 4 s (docs/reliability.md): 4 legs or fewer tip over (a segment upside
#: down within 3 s: too few legs to hold the body's pitch), 5 walk; from 40 legs
#: (`PYBULLET_MAX_LEGS`) the multibody blows up, 39 walk. MuJoCo: the same smallest
#: robot (measured likewise), and no limit up to the 100 legs tested walking
#: (tests/scenarios/test_long_body.py).
SUPPORTED_LEGS: dict[str, tuple[int, int]] = {
    "pybullet": (5, PYBULLET_MAX_LEGS),
    "mujoco": (5, 100),
}
SUPPORTED_LEGS_REASON = {
    "pybullet": "fewer tip over; from 40 legs PyBullet's multibody blows up: "
    "engine=mujoco runs up to 100",
    "mujoco": "fewer tip over; 100 is the longest robot tested",
}

#: Stiffest pitch spring an engine integrates stably, as k·dt² (N·m/rad · s²): the
#: largest ``body_stiffness`` whose step has a spectral radius ≤ 1 on the default
#: 20-leg robot, times the step squared, the lowest of three steps measured
#: (PyBullet: 1.30e-3 N·m/rad at 0.2 ms, 9.4e-3 at 0.1 ms, 4.5e-2 at 50 µs — its
#: explicit dampers lower the limit at long steps; MuJoCo: 3.3e-3 at 0.25 ms,
#: 1.10e-2 at 0.125 ms, 3.9e-2 at 62.5 µs). Conservative by up to 2.2× (PyBullet at
#: 50 µs); the engine's exact check when the world is built is the final word.
BODY_STIFFNESS_STEP_LIMIT: dict[str, float] = {"pybullet": 5.2e-11, "mujoco": 1.5e-10}
#: Fewest working legs a robot keeps after its losses: as `SUPPORTED_LEGS`' smallest
#: robot, fewer cannot hold the body's pitch.
MIN_WORKING_LEGS = 5

#: Bounded work: a run may take at most this many physics steps (settling included).
#: The default run is 1.0e5 steps (≈ 35 s of wall time at 20 legs); 1e7 is ≈ an hour.
MAX_PHYSICS_STEPS = 10_000_000
#: Longest settling before t = 0 (s): 50 × the default, whose slowest support mode
#: has decayed by e⁻⁴ after 0.2 s.
MAX_SETTLE_TIME = 10.0
#: Shortest physics step (s): 200 × below the default, 1/1000 of the period of the
#: stiffest mode (≈ 1.1 ms).
MIN_PHYSICS_DT = 1.0e-6
#: Most constraint-solver iterations per step (bounded work; Bullet's default is 50).
MAX_SOLVER_ITERATIONS = 1000


def engine_name(cfg: RunConfig) -> str:
    """The physics engine a config selects (``cfg.engine.name``)."""
    return str(cfg.engine.name)


def supported_legs(cfg: RunConfig) -> tuple[int, int]:
    """(smallest, largest) n_legs that run with the config's engine (`SUPPORTED_LEGS`)."""
    name = engine_name(cfg)
    if name not in SUPPORTED_LEGS:
        raise ConfigError(
            "engine",
            name,
            f"one of {sorted(SUPPORTED_LEGS)} (an engine with "
            f"a measured robot-size range, SUPPORTED_LEGS)",
        )
    return SUPPORTED_LEGS[name]


def robot_mass(r: RobotConfig) -> float:
    """Total mass of the robot (kg): N leg bases and feet, N+1 pitch joints."""
    return r.n_legs * (r.mass_c + r.mass_foot) + (r.n_legs + 1) * r.mass_t


def _positive(name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise ConfigError(name, value, "a finite number > 0")


def _nonnegative(name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
        raise ConfigError(name, value, "a finite number >= 0")


def _in_open(name: str, value: float, lo: float, hi: float, lo_name: str, hi_name: str) -> None:
    if not (lo < value < hi):
        raise ConfigError(name, value, f"({lo_name}, {hi_name}) = ({lo!r}, {hi!r})")


def _at_most(name: str, value: float, limit: float, limit_name: str) -> None:
    if not value <= limit:
        raise ConfigError(name, value, f"≤ {limit_name} = {limit!r}")


def check_fields(obj: Any, prefix: str = "") -> None:
    """Every field of a config tree is known and every number in it finite.

    Complete by construction: it walks the dataclass fields themselves, so a field
    added to a schema is covered without being listed. Unknown keys are the attributes
    a dataclass instance has beyond its fields (what ``+robot.foo=1`` leaves after
    OmegaConf.to_object); numbers are every int/float field and every element of a
    list field (None stands for "not set" in the Optional fields and is allowed).
    """
    names = {f.name for f in fields(obj)}
    for key, value in vars(obj).items():
        if key not in names:
            raise ConfigError(
                f"{prefix}{key}",
                value,
                f"a field of {type(obj).__name__}: {', '.join(sorted(names))}",
            )
    for f in fields(obj):
        value = getattr(obj, f.name)
        path = f"{prefix}{f.name}"
        if is_dataclass(value):
            check_fields(value, f"{path}.")
            continue
        items = enumerate(value) if isinstance(value, (list, tuple)) else [(None, value)]
        for i, v in items:
            if is_dataclass(v):
                check_fields(v, f"{path}[{i}].")
                continue
            if isinstance(v, float) and not math.isfinite(v):
                raise ConfigError(path if i is None else f"{path}[{i}]", v, "a finite number")


def _check_robot(cfg: RunConfig) -> None:
    r = cfg.robot
    lo, hi = supported_legs(cfg)
    if not (lo <= r.n_legs <= hi):
        raise ConfigError(
            "robot.n_legs",
            r.n_legs,
            f"{lo} ≤ n_legs ≤ {hi} on engine={engine_name(cfg)} "
            f"({SUPPORTED_LEGS_REASON[engine_name(cfg)]})",
        )
    for name in (
        "t_to_c",
        "c_to_t",
        "mass_c",
        "mass_t",
        "mass_foot",
        "body_radius",
        "foot_radius",
        "leg_length_min",
        "leg_length_max",
        "hip_angle_limit",
        "leg_stiffness",
        "hip_stiffness",
        "body_stiffness",
    ):
        _positive(f"robot.{name}", getattr(r, name))
    for name in ("leg_damping", "hip_damping", "body_damping", "foot_friction", "body_friction"):
        _nonnegative(f"robot.{name}", getattr(r, name))
    if r.hip_angle_limit >= math.pi / 2:
        raise ConfigError("robot.hip_angle_limit", r.hip_angle_limit, "(0, π/2) rad")
    if r.leg_length_max <= r.leg_length_min:
        raise ConfigError(
            "robot.leg_length_max",
            r.leg_length_max,
            f"> robot.leg_length_min = {r.leg_length_min!r}",
        )
    if r.foot_radius >= r.leg_length_min:
        raise ConfigError(
            "robot.foot_radius", r.foot_radius, f"< robot.leg_length_min = {r.leg_length_min!r}"
        )


def lost_leg_numbers(r: RobotConfig) -> list[int]:
    """Every leg the run loses, from the start or by an event (1 = head)."""
    return [*r.lost_legs, *(e.leg for e in r.leg_loss_events)]


def _check_lost_legs(cfg: RunConfig) -> None:
    """``robot.lost_legs`` and ``robot.leg_loss_events``: real legs, each lost once,
    enough left to stand, every event within the run."""
    r = cfg.robot
    for i, e in enumerate(r.leg_loss_events):
        if not isinstance(e, LegLossEvent):  # programmatic configs skip OmegaConf's typing
            raise ConfigError(
                f"robot.leg_loss_events[{i}]", e, "an event {t: seconds, leg: leg number}"
            )
    seen: set[int] = set()
    fields_of = [("robot.lost_legs", i, leg) for i, leg in enumerate(r.lost_legs)] + [
        ("robot.leg_loss_events", i, e.leg) for i, e in enumerate(r.leg_loss_events)
    ]
    for name, i, leg in fields_of:
        where = f"{name}[{i}]" if name == "robot.lost_legs" else f"{name}[{i}].leg"
        if not (isinstance(leg, int) and 1 <= leg <= r.n_legs):
            raise ConfigError(
                where, leg, f"a leg number in [1, robot.n_legs = {r.n_legs}] (1 = head)"
            )
        if leg in seen:
            raise ConfigError(where, leg, "a leg not already lost (each leg is lost once)")
        seen.add(leg)
    working = r.n_legs - len(seen)
    if working < MIN_WORKING_LEGS:
        raise ConfigError(
            "robot.lost_legs",
            sorted(seen),
            f"at most robot.n_legs − {MIN_WORKING_LEGS} = {r.n_legs - MIN_WORKING_LEGS} "
            f"legs lost, with robot.leg_loss_events (fewer than {MIN_WORKING_LEGS} working "
            f"legs cannot hold the body's pitch)",
        )
    for i, e in enumerate(r.leg_loss_events):
        if not (0.0 <= e.t <= cfg.sim.duration):
            raise ConfigError(
                f"robot.leg_loss_events[{i}].t",
                e.t,
                f"[0, sim.duration = {cfg.sim.duration!r}] s (an event after the run never fires)",
            )


def _check_body_profile(cfg: RunConfig) -> None:
    """The pitch spring and damper profiles, and the stiffest pitch spring against the
    engine's step (`BODY_STIFFNESS_STEP_LIMIT`)."""
    r = cfg.robot
    for name in ("body_stiffness_profile", "body_damping_profile"):
        profile = getattr(r, name)
        if profile and len(profile) != r.n_legs - 1:
            raise ConfigError(
                f"robot.{name}",
                profile,
                f"empty or robot.n_legs − 1 = {r.n_legs - 1} factors (joints T_2 … T_N)",
            )
        for i, factor in enumerate(profile):
            if name == "body_stiffness_profile":
                _positive(f"robot.{name}[{i}]", factor)
            else:
                _nonnegative(f"robot.{name}[{i}]", factor)
    stiffest = r.body_stiffness * max(r.body_stiffness_profile, default=1.0)
    name = engine_name(cfg)
    dt_name, dt = physics_step(cfg)
    limit = BODY_STIFFNESS_STEP_LIMIT[name] / dt**2
    if stiffest > limit:
        raise ConfigError(
            "robot.body_stiffness_profile" if r.body_stiffness_profile else "robot.body_stiffness",
            stiffest if r.body_stiffness_profile else r.body_stiffness,
            f"a stiffest pitch spring (robot.body_stiffness × robot.body_stiffness_profile) "
            f"≤ {limit:.3g} N·m/rad, the most engine={name} integrates stably at "
            f"{dt_name} = {dt!r} s (BODY_STIFFNESS_STEP_LIMIT / dt²: shorten {dt_name} "
            f"for a stiffer body)",
        )


def _check_controller(cfg: RunConfig) -> None:
    r, c, s = cfg.robot, cfg.controller, cfg.sim
    _positive("sim.control_dt", s.control_dt)  # the bounds below divide by it
    if isinstance(c, BaselineConfig):
        _positive("controller.period", c.period)
        if not c.period >= 2 * s.control_dt:
            raise ConfigError(
                "controller.period",
                c.period,
                f"≥ 2·sim.control_dt = {2 * s.control_dt!r} s (the clock is "
                f"sampled every control step)",
            )
        if not (0.0 < c.duty_factor < 1.0):
            raise ConfigError("controller.duty_factor", c.duty_factor, "(0, 1)")
        if not (0.0 <= c.phase_lag < 1.0):
            raise ConfigError("controller.phase_lag", c.phase_lag, "[0, 1) cycles")
    for name in ("v_stance", "v_swing", "v_landing", "x_aep", "x_pep", "l_bar", "cos_phi_min"):
        _positive(f"controller.{name}", getattr(c, name))
    for name in ("v_stance", "v_swing", "v_landing"):
        # A leg that sweeps its whole angular range in one control step is not controlled.
        _at_most(
            f"controller.{name}",
            getattr(c, name),
            r.hip_angle_limit / s.control_dt,
            "robot.hip_angle_limit / sim.control_dt (rad/s)",
        )
    _nonnegative("controller.beta", c.beta)
    _in_open("controller.x_wait", c.x_wait, -c.x_pep, c.x_aep, "−x_pep", "x_aep")
    # A stance foot's x_L lies in [−x_PEP, x_AEP]: beyond, x_lost and x_get would act
    # like the stroke limit itself (or never).
    if not (-c.x_pep < c.x_lost <= c.x_aep):
        raise ConfigError(
            "controller.x_lost", c.x_lost, f"> −x_pep = {-c.x_pep!r} and ≤ x_aep = {c.x_aep!r}"
        )
    if not (-c.x_pep <= c.x_get < c.x_aep):
        raise ConfigError(
            "controller.x_get", c.x_get, f"< x_aep = {c.x_aep!r} and ≥ −x_pep = {-c.x_pep!r}"
        )
    if c.cos_phi_min >= 1.0:
        raise ConfigError("controller.cos_phi_min", c.cos_phi_min, "(0, 1)")
    if c.lost_front_neighbour not in LOST_FRONT_NEIGHBOURS:
        raise ConfigError(
            "controller.lost_front_neighbour",
            c.lost_front_neighbour,
            " | ".join(LOST_FRONT_NEIGHBOURS),
        )
    if not (r.leg_length_min < c.l_bar < r.leg_length_max):
        raise ConfigError(
            "controller.l_bar",
            c.l_bar,
            f"(robot.leg_length_min, robot.leg_length_max) = "
            f"({r.leg_length_min!r}, {r.leg_length_max!r})",
        )
    if not (c.l_bar + c.beta < r.leg_length_max):
        raise ConfigError(
            "controller.beta",
            c.beta,
            f"< robot.leg_length_max − l_bar = {r.leg_length_max - c.l_bar!r}",
        )
    # the larger stroke limit, named by its own field (x_pep beyond reach is x_pep's fault)
    field, stroke = max(
        ("controller.x_aep", c.x_aep), ("controller.x_pep", c.x_pep), key=lambda f: f[1]
    )
    if stroke >= c.l_bar * math.sin(r.hip_angle_limit):
        raise ConfigError(
            field,
            stroke,
            f"< l_bar·sin(robot.hip_angle_limit) = "
            f"{c.l_bar * math.sin(r.hip_angle_limit)!r} (the leg must reach "
            f"its stroke limits)",
        )


def _check_load(cfg: RunConfig) -> None:
    """The robot's weight against the contact threshold and the legs (after both the
    robot and the controller have been checked: it reads controller.l_bar)."""
    r, c, s = cfg.robot, cfg.controller, cfg.sim
    _positive("sim.gravity", s.gravity)
    _positive("controller.n_contact", c.n_contact)
    weight = robot_mass(r) * s.gravity
    # No foot of a robot standing under gravity alone carries more than its whole weight:
    # a threshold above it could never be sensed (robot.mass_* too small, or n_contact
    # too large).
    if not c.n_contact < weight:
        raise ConfigError(
            "controller.n_contact",
            c.n_contact,
            f"< the robot's weight = {weight!r} N (robot.mass_*, sim.gravity): "
            f"no foot can sense more",
        )
    # The weight shared by every leg must not compress them beyond their stroke between
    # L̄ and the shortest leg: heavier, the body lies on the ground (mass_c=1e3 "walked"
    # 0 m and ended ok).
    working = r.n_legs - len(lost_leg_numbers(r))
    sag = weight / (working * r.leg_stiffness)
    room = c.l_bar - r.leg_length_min
    if not sag < room:
        raise ConfigError(
            "robot.mass_c",
            r.mass_c,
            f"a robot weight (robot.mass_*, sim.gravity) < working legs · "
            f"robot.leg_stiffness · (controller.l_bar − robot.leg_length_min) "
            f"= {working * r.leg_stiffness * room!r} N: with every working leg down "
            f"they sag {sag!r} m, more than the {room!r} m a leg can give",
        )


def physics_step(cfg: RunConfig) -> tuple[str, float]:
    """(field, value) of the physics step (s), the engine's: ``engine.physics_dt``."""
    return "engine.physics_dt", cfg.engine.physics_dt


def _check_sim(cfg: RunConfig) -> None:
    r, s = cfg.robot, cfg.sim
    for name in (
        "duration",
        "control_dt",
        "record_dt",
        "max_linear_joint_velocity",
        "max_angular_joint_velocity",
        "max_penetration",
    ):
        _positive(f"sim.{name}", getattr(s, name))
    dt_name, dt = physics_step(cfg)
    _positive(dt_name, dt)
    if not dt >= MIN_PHYSICS_DT:
        raise ConfigError(dt_name, dt, f"≥ MIN_PHYSICS_DT = {MIN_PHYSICS_DT} s")
    _check_engine(cfg.engine)
    _nonnegative("sim.initial_clearance", s.initial_clearance)
    _at_most(
        "sim.initial_clearance",
        s.initial_clearance,
        cfg.controller.l_bar,
        "controller.l_bar (placed, not dropped)",
    )
    _nonnegative("sim.settle_time", s.settle_time)
    _at_most("sim.settle_time", s.settle_time, MAX_SETTLE_TIME, "MAX_SETTLE_TIME (s)")
    _at_most(
        "sim.max_penetration",
        s.max_penetration,
        r.foot_radius,
        "robot.foot_radius (deeper, a foot's centre is in the ground)",
    )
    for name, base, base_name in (
        ("control_dt", dt, dt_name),
        ("record_dt", s.control_dt, "sim.control_dt"),
    ):
        ratio = getattr(s, name) / base
        if (
            not math.isfinite(ratio)  # e.g. 1e308 / 1e-6: no whole multiple to round to
            or ratio < 1.0 - 1e-9
            or abs(ratio - round(ratio)) > 1e-6 * ratio
        ):
            raise ConfigError(
                f"sim.{name}", getattr(s, name), f"a whole multiple of {base_name} = {base!r}"
            )
    if s.duration < s.record_dt:
        raise ConfigError("sim.duration", s.duration, f"≥ sim.record_dt = {s.record_dt!r}")
    steps = (s.settle_time + s.duration) / dt
    if steps > MAX_PHYSICS_STEPS:
        raise ConfigError(
            "sim.duration",
            s.duration,
            f"(sim.settle_time + sim.duration) / {dt_name} ≤ "
            f"{MAX_PHYSICS_STEPS} physics steps (bounded work; this is "
            f"{steps:.3g}: lengthen {dt_name} or shorten the run)",
        )


def _check_terrain_against_robot(cfg: RunConfig) -> None:
    """Terrain sizes that only make sense against the robot and the sim."""
    r, t, s = cfg.robot, cfg.terrain, cfg.sim
    body_length = r.n_legs * (r.t_to_c + r.c_to_t)
    if not (t.x_start < -body_length):
        raise ConfigError(
            "terrain.x_start",
            t.x_start,
            f"< −(body length) = {-body_length!r} (the robot starts with its head at x = 0)",
        )
    if isinstance(t, BumpsConfig):
        # A rise taller than the longest leg: no foot on the ground before it reaches it.
        _at_most("terrain.height", t.height, r.leg_length_max, "robot.leg_length_max")
    # On a slope a standing robot's feet hold it only if tan(slope) < the friction
    # coefficient (Coulomb: tangential load / normal load = tan slope).
    if t.slope != 0.0 and not math.tan(abs(t.slope)) < r.foot_friction:
        raise ConfigError(
            "terrain.slope",
            t.slope,
            f"|slope| < atan(robot.foot_friction) = {math.atan(r.foot_friction)!r} rad "
            f"(steeper, the standing robot slides down)",
        )
    if isinstance(t, PatchConfig):
        _check_patch_against_robot(cfg, t)
    if isinstance(t, ProfileConfig):
        _, height, line = read_profile(t.path)
        rise = np.abs(np.diff(height))
        if rise.size and rise.max() > r.leg_length_max:
            k = int(np.argmax(rise)) + 1
            raise ConfigError(
                field_at(int(line[k])),
                float(height[k]),
                f"a rise from the previous sample ≤ robot.leg_length_max = "
                f"{r.leg_length_max!r} m (taller, no foot reaches the ground before it)",
            )
    if isinstance(t, ScaffoldConfig):
        _at_most(
            "terrain.restore_max_rise", t.restore_max_rise, r.leg_length_max, "robot.leg_length_max"
        )
        _at_most(
            "terrain.restore_max_press",
            t.restore_max_press,
            s.max_penetration,
            "sim.max_penetration (deeper is reported as a divergence)",
        )


#: Least contact damping PyBullet can give a soft piece (N·s/m): a contact sums the
#: piece's damping with the robot link's default 0.1 engine units = 1e-4 N·s/m
#: (`centipede.engine.pybullet_world`).
PYBULLET_MIN_CONTACT_DAMPING = 1.0e-4


def _check_patch_against_robot(cfg: RunConfig, t: PatchConfig) -> None:
    """A patch's friction is the foot's coefficient on it, and a body point's is scaled
    alike (`terrains.model.GroundPiece.friction`): that needs a foot coefficient > 0.
    A soft patch must hold the robot within the divergence check's penetration."""
    r, s = cfg.robot, cfg.sim
    if t.friction is not None and not r.foot_friction > 0:
        raise ConfigError(
            "robot.foot_friction",
            r.foot_friction,
            "> 0 with terrain.friction set (the patch scales the robot's coefficients "
            "by terrain.friction / robot.foot_friction)",
        )
    if t.stiffness is not None and t.stiffness > 0:  # ≤ 0: refused by validate_terrain
        # The whole weight on one foot must sink less than sim.max_penetration, beyond
        # which the run is stopped as a solver failure.
        weight = robot_mass(r) * s.gravity
        if not weight / t.stiffness < s.max_penetration:
            raise ConfigError(
                "terrain.stiffness",
                t.stiffness,
                f"> the robot's weight / sim.max_penetration = "
                f"{weight / s.max_penetration!r} N/m (softer, the robot standing on one "
                f"foot sinks deeper than the penetration that stops a run)",
            )
    if (
        t.damping is not None
        and engine_name(cfg) == "pybullet"
        and 0 <= t.damping < PYBULLET_MIN_CONTACT_DAMPING
    ):
        raise ConfigError(
            "terrain.damping",
            t.damping,
            f"≥ {PYBULLET_MIN_CONTACT_DAMPING} N·s/m on engine=pybullet (the robot links' "
            f"own contact damping, which Bullet adds to the piece's)",
        )


def validate(cfg: RunConfig) -> None:
    """Check every field once; raise ConfigError on the first violation.

    Types and the keys given without ``+`` are enforced by the structured schema when
    Hydra composes; this refuses unknown keys added with ``+``, non-finite numbers
    anywhere (`check_fields`), and the physical and MODEL.md ranges. The engine's own
    check of its step (`Engine.check_step_stable`) runs when the world is built
    and is reported as an invalid config too (`centipede.simulation.run`).
    """
    check_fields(cfg)
    _check_robot(cfg)
    _check_lost_legs(cfg)
    _check_controller(cfg)
    _check_load(cfg)
    _check_sim(cfg)
    _check_body_profile(cfg)
    _check_terrain_against_robot(cfg)
    validate_terrain(cfg.terrain, cfg.sim.duration)
    if not (0 <= cfg.seed < 2**32):
        raise ConfigError("seed", cfg.seed, "an integer in [0, 2**32)")


def register_configs() -> None:
    """Register the schemas in Hydra's ConfigStore.

    Each yaml in ``centipede/conf/<group>/`` names its schema first in its defaults list
    (``- /schema/<group>/<name>@_here_``), so a misspelt key or a wrong type is refused
    when Hydra composes. The schemas live in their own groups (``schema/robot``,
    ``schema/terrain``, ...), not in the groups a user chooses from, so that
    ``terrain=gaps_schema`` is refused rather than offered. Terrain scenarios have a
    schema each (``flat`` — also ``slope`` —, ``scaffold``, ``gaps``, ``bumps``,
    ``patch`` — ``slippery``, ``soft`` —, ``profile``).
    """
    cs = ConfigStore.instance()
    cs.store(name="run_schema", node=RunConfig)
    cs.store(group="schema/robot", name="robot", node=RobotConfig)
    cs.store(group="schema/controller", name="controller", node=ControllerConfig)
    cs.store(group="schema/controller", name="baseline", node=BaselineConfig)
    cs.store(group="schema/terrain", name="flat", node=TerrainConfig)
    cs.store(group="schema/terrain", name="scaffold", node=ScaffoldConfig)
    cs.store(group="schema/terrain", name="gaps", node=GapsConfig)
    cs.store(group="schema/terrain", name="bumps", node=BumpsConfig)
    cs.store(group="schema/terrain", name="patch", node=PatchConfig)
    cs.store(group="schema/terrain", name="profile", node=ProfileConfig)
    cs.store(group="schema/sim", name="sim", node=SimConfig)
    cs.store(group="schema/engine", name="pybullet", node=PybulletConfig)
    cs.store(group="schema/engine", name="mujoco", node=MujocoConfig)


def as_dict(obj: Any) -> Any:
    """A dataclass tree as plain dicts (for the manifest)."""
    if hasattr(obj, "__dataclass_fields__"):
        return {f.name: as_dict(getattr(obj, f.name)) for f in fields(obj)}
    if isinstance(obj, list):
        return [as_dict(v) for v in obj]
    return obj


__all__ = [
    "BODY_STIFFNESS_STEP_LIMIT",
    "BaselineConfig",
    "ConfigError",
    "LegLossEvent",
    "ControllerConfig",
    "MujocoConfig",
    "PybulletConfig",
    "ENGINE_MAX_DOF",
    "PYBULLET_MAX_LEGS",
    "RobotConfig",
    "RunConfig",
    "SimConfig",
    "as_dict",
    "lost_leg_numbers",
    "max_legs",
    "physics_step",
    "register_configs",
    "robot_dof",
    "supported_legs",
    "validate",
]
