"""The engine interface: what the simulation loop asks of a physics engine.

The loop (`centipede.simulation`) senses, controls and records once per control step and
hands the engine a whole control step: the controller's commands (target angular
velocity of every leg-base RTS, target natural length of every leg RTS) and the number
of physics steps to take with them. The engine advances the natural angles (the time
integral of the commanded angular velocity, clamped to the leg's range) inside, so an
engine that can step in C does so without a Python call per physics step.

Everything crossing this interface is SI (m, rad, N, s) and numpy arrays of fixed shape;
``n`` is the number of legs. Two adapters implement it, each the only importer of its
engine: `centipede.engine.pybullet_world.PybulletWorld` and
`centipede.engine.mujoco_world.MujocoWorld`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from centipede.kinematics import BodyPose, JointCoordinates


class UnstableStepError(RuntimeError):
    """The physics step is too long for the model's springs on this engine (a refusal
    of the config, raised when the world is built, before anything is simulated)."""


@dataclass(frozen=True)
class ContactReading:
    """Contact forces after the last physics step, SI.

    foot: (n,) summed normal force on each foot (N).
    body: (2n+1,) summed normal force on the body points T_1, C_1, …, T_N+1 (N).
    max_penetration: deepest penetration of any robot point into the ground (m, ≥ 0).
    """

    foot: np.ndarray
    body: np.ndarray
    max_penetration: float


@dataclass(frozen=True)
class DeepestContact:
    """Where the robot is deepest in the ground after the last step, for the reason of
    a diverged run: the robot's collision point (``L_i`` a foot; ``T_i`` / ``C_i`` a body
    point on MuJoCo; ``segment i`` on PyBullet, whose collision body is a whole
    segment), the ground piece it is in, the contact point's x and z (m, the ground's
    frame) and its depth (m, ≥ 0)."""

    point: str
    piece: str
    x: float
    z: float
    depth: float

    def describe(self) -> str:
        return f"at {self.point} in piece '{self.piece}' (x = {self.x:.5f} m, z = {self.z:.6f} m)"


class Engine(Protocol):
    """One simulated world (terrain and robot) in one engine instance."""

    #: Short engine name, as in the config group (``pybullet``, ``mujoco``).
    name: str

    def set_pose(
        self, q: JointCoordinates, natural_angle: np.ndarray, natural_length: np.ndarray
    ) -> None:
        """Place the robot at joint positions ``q`` (SI), at rest, with the RTS natural
        angles (n,) rad and lengths (n,) m, and no commanded angular velocity."""

    def command(
        self,
        angular_velocity: np.ndarray,
        natural_length: np.ndarray,
        natural_angle: np.ndarray | None = None,
    ) -> None:
        """Take the controller's targets for the coming control step: (n,) rad/s for
        the natural angles, (n,) m for the natural lengths, and — from a controller that
        prescribes it (the clock-driven baseline) — the natural angles themselves (rad),
        clamped to ±``robot.hip_angle_limit``."""

    def advance(self, steps: int) -> None:
        """Take ``steps`` physics steps of ``engine.physics_dt`` with the current commands,
        integrating the natural angles at every step."""

    def natural_angle(self) -> np.ndarray:
        """The RTS natural angles now (n,), rad."""

    def joint_state(self) -> tuple[JointCoordinates, JointCoordinates]:
        """Joint positions and velocities, SI (m, rad; m/s, rad/s)."""

    def pose(self) -> BodyPose:
        """World positions of the robot's points now (SI)."""

    def contacts(self, pose: BodyPose) -> ContactReading:
        """Normal forces of the robot's contacts with the ground after the last step."""

    def deepest_contact(self) -> DeepestContact | None:
        """The deepest robot–ground contact after the last step; None without contact.
        Asked only when a run diverges by penetration (it is not on the hot path)."""

    def engine_warning(self) -> str | None:
        """A sentence if the engine itself reported a numerical failure since the last
        call (e.g. MuJoCo's bad-acceleration reset), else None."""

    def lose_leg(self, leg: int) -> None:
        """Lose leg ``leg`` (0-based) for good: its foot's collisions off, so it neither
        touches nor senses the ground (`centipede.leg_loss`)."""

    def remove_piece(self, name: str) -> None:
        """Take a ground piece out of the collision world (it keeps its engine id)."""

    def restore_piece(self, name: str, top: float) -> None:
        """Put a ground piece back, its top at ``top`` (m)."""

    def check_step_stable(self) -> float | None:
        """Raise UnstableStepError if ``engine.physics_dt`` cannot integrate the springs
        stably; return the step's spectral radius (None where the scheme has no bound)."""

    def engine_parameters(self) -> dict:
        """The engine's name, version and every setting that decides the result."""

    def close(self) -> None:
        """Release the engine instance."""
