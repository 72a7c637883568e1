"""Signs that a simulation has stopped being physics.

Each check names what failed, where and by how much, so a diverged run's summary says
why it stopped. Thresholds come from the config (SI).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from centipede.config import RobotConfig, SimConfig
from centipede.engine import ContactReading, DeepestContact
from centipede.kinematics import BodyPose, JointCoordinates

_ROLES = ("root", "pitch", "hip", "leg")
_ROOT_NAMES = ("root_x", "root_z", "root_pitch")


def _joint_name(role: str, k: int) -> str:
    if role == "root":
        return _ROOT_NAMES[k]
    if role == "pitch":
        return f"pitch joint T_{k + 2}"
    return f"{role} of leg {k + 1}"


def _at_clamp(qd: JointCoordinates, sim: SimConfig) -> str | None:
    """The first joint whose speed reached 99 % of the engine's clamp."""
    groups = (
        (
            "root",
            np.array([0, 1]),
            sim.max_linear_joint_velocity,
            "sim.max_linear_joint_velocity",
            "m/s",
        ),
        ("leg", None, sim.max_linear_joint_velocity, "sim.max_linear_joint_velocity", "m/s"),
        (
            "root",
            np.array([2]),
            sim.max_angular_joint_velocity,
            "sim.max_angular_joint_velocity",
            "rad/s",
        ),
        ("pitch", None, sim.max_angular_joint_velocity, "sim.max_angular_joint_velocity", "rad/s"),
        ("hip", None, sim.max_angular_joint_velocity, "sim.max_angular_joint_velocity", "rad/s"),
    )
    for role, select, clamp, name, unit in groups:
        values = getattr(qd, role)
        index = np.arange(values.size) if select is None else select
        hit = index[np.abs(values[index]) >= 0.99 * clamp]
        if hit.size:
            k = int(hit[0])
            return (
                f"{_joint_name(role, k)} reached the engine's velocity clamp "
                f"(|v| = {abs(values[k]):.4g} {unit}, {name} = {clamp:g})"
            )
    return None


def _physical(
    q: JointCoordinates,
    qd: JointCoordinates,
    pose: BodyPose,
    contacts: ContactReading,
    robot: RobotConfig,
    sim: SimConfig,
) -> bool:
    """All checks at once, for the common case (every control step): True if none
    fails. Comparisons with NaN are False, so non-finite values fail here too: each
    check compares its values one by one (a NaN pitch makes ψ NaN), never through
    Python's ``max``, which skips a NaN that is not its first argument."""
    linear = 0.99 * sim.max_linear_joint_velocity
    angular = 0.99 * sim.max_angular_joint_velocity
    r = qd.root
    return bool(
        abs(r[0]) < linear
        and abs(r[1]) < linear
        and abs(r[2]) < angular
        and np.abs(qd.leg).max() < linear
        and np.abs(qd.hip).max() < angular
        and (not qd.pitch.size or np.abs(qd.pitch).max() < angular)
        and contacts.max_penetration <= sim.max_penetration
        and np.abs(pose.psi).max() <= np.pi / 2
        and q.leg.min() > 0.0
        and q.leg.max() <= 2.0 * robot.leg_length_max
        and np.isfinite(q.root).all()
        and np.isfinite(q.hip).all()
    )


def divergence_reason(
    q: JointCoordinates,
    qd: JointCoordinates,
    pose: BodyPose,
    contacts: ContactReading,
    robot: RobotConfig,
    sim: SimConfig,
    locate: Callable[[], DeepestContact | None] | None = None,
) -> str | None:
    """None while the state is physical, else a sentence saying what went wrong.
    ``locate`` (the engine's `deepest_contact`) is asked where a penetration is, only
    when that is the reason, so the sentence says which point and which piece."""
    if _physical(q, qd, pose, contacts, robot, sim):
        return None
    for label, coords in (("position", q), ("velocity", qd)):
        for role in _ROLES:
            values = getattr(coords, role)
            bad = np.flatnonzero(~np.isfinite(values))
            if bad.size:
                return f"non-finite joint {label} at {_joint_name(role, int(bad[0]))}"
    clamped = _at_clamp(qd, sim)
    if clamped:
        return clamped
    if contacts.max_penetration > sim.max_penetration:
        where = locate() if locate is not None else None
        return (
            f"a robot point is {contacts.max_penetration:.3g} m deep in the ground "
            + (f"{where.describe()} " if where is not None else "")
            + f"(limit sim.max_penetration = {sim.max_penetration:.3g} m)"
        )
    flipped = np.flatnonzero(np.abs(pose.psi) > np.pi / 2)
    if flipped.size:
        i = int(flipped[0])
        return f"segment {i + 1} is upside down (pitch {pose.psi[i]:.3f} rad)"
    stretched = np.flatnonzero((q.leg <= 0.0) | (q.leg > 2.0 * robot.leg_length_max))
    if stretched.size:
        i = int(stretched[0])
        return f"leg {i + 1} has length {q.leg[i]:.3g} m, outside (0, 2 × robot.leg_length_max]"
    return None
