"""The robot's mechanical model as data, SI, built once from `RobotConfig` and handed to
every engine adapter (URDF for PyBullet, MjSpec for MuJoCo), so the two engines cannot
disagree about what the robot is.

Kinematic tree (MODEL.md §2, paper Fig. 4), head first, every rotation about +y:

    root (slide x, slide z, hinge y at T_1) ─ seg_1
    seg_i ─(hinge y at C_i: the leg base, θ_i)─(slide along the leg: l_i)─ foot_i
    seg_i ─(hinge y at T_i+1: the pitch spring)─ seg_i+1

``seg_i`` carries the point masses T_i (at its origin, the joint) and C_i (``t_to_c``
behind it); the last segment also carries T_N+1. A foot carries L_i. Point masses are
modelled as small solid spheres (their collision spheres), so every moving part has a
positive inertia. Joint order (both engines): root x, z, pitch, then hip_i, leg_i,
pitch_i+1 per segment. MuJoCo can build the same mechanism rooted at the middle segment
(``engine.tree_root``, `centipede.engine.mujoco_world.root_segment`) and reports its
joints in these head-rooted coordinates either way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from centipede.config import RobotConfig

#: Half-width of the ground boxes across the plane (m), for every engine; any value > 0
#: works for a planar robot whose every point has y = 0.
GROUND_HALF_WIDTH = 0.01


@dataclass(frozen=True)
class PointMass:
    """A point mass as a small solid sphere, SI: mass (kg), position (m) in its link's
    frame (x forward along the segment, z its normal), radius (m)."""

    name: str
    mass: float
    x: float
    z: float
    radius: float


@dataclass(frozen=True)
class Inertial:
    """Mass properties of a rigid group of point masses: total mass, centre (x, z) and
    the principal moments (ixx, iyy, izz) about it (the points lie in the x–z plane at
    y = 0, so the products of inertia vanish). Units follow the points'."""

    mass: float
    x: float
    z: float
    ixx: float
    iyy: float
    izz: float


def segment_points(robot: RobotConfig, i: int) -> list[PointMass]:
    """Point masses of segment ``i`` (1-based): T_i at the origin, C_i behind it, and
    T_N+1 on the last segment."""
    points = [
        PointMass(f"T_{i}", robot.mass_t, 0.0, 0.0, robot.body_radius),
        PointMass(f"C_{i}", robot.mass_c, -robot.t_to_c, 0.0, robot.body_radius),
    ]
    if i == robot.n_legs:
        points.append(
            PointMass(
                f"T_{i + 1}", robot.mass_t, -(robot.t_to_c + robot.c_to_t), 0.0, robot.body_radius
            )
        )
    return points


def foot_point(robot: RobotConfig, i: int) -> PointMass:
    """The foot L_i, at the origin of its link."""
    return PointMass(f"L_{i}", robot.mass_foot, 0.0, 0.0, robot.foot_radius)


def inertial(points: list[PointMass]) -> Inertial:
    """Mass properties of rigidly joined point masses (solid spheres of their radii)."""
    total = sum(p.mass for p in points)
    cx = sum(p.mass * p.x for p in points) / total
    cz = sum(p.mass * p.z for p in points) / total
    iyy = sum(
        p.mass * ((p.x - cx) ** 2 + (p.z - cz) ** 2) + 0.4 * p.mass * p.radius**2 for p in points
    )
    ixx = sum(p.mass * (p.z - cz) ** 2 + 0.4 * p.mass * p.radius**2 for p in points)
    izz = sum(p.mass * (p.x - cx) ** 2 + 0.4 * p.mass * p.radius**2 for p in points)
    return Inertial(total, cx, cz, ixx, iyy, izz)


def scaled(points: list[PointMass], length: float, mass: float) -> list[PointMass]:
    """The same points in other units (engine value = SI value × factor)."""
    return [
        PointMass(p.name, p.mass * mass, p.x * length, p.z * length, p.radius * length)
        for p in points
    ]


def segment_length(robot: RobotConfig) -> float:
    """Distance T_i → T_i+1 (m)."""
    return robot.t_to_c + robot.c_to_t


def total_mass(robot: RobotConfig) -> float:
    """Mass of the whole robot (kg)."""
    n = robot.n_legs
    return n * (robot.mass_c + robot.mass_foot) + (n + 1) * robot.mass_t


def pitch_constants(robot: RobotConfig) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness (N·m/rad) and damping (N·m·s/rad) of the pitch springs at T_2 … T_N
    ((n−1,) each, head first): ``body_stiffness`` and ``body_damping`` times their
    profiles (factors of 1 where a profile is empty)."""
    n = robot.n_legs - 1
    k = np.asarray(robot.body_stiffness_profile or np.ones(n), dtype=float)
    c = np.asarray(robot.body_damping_profile or np.ones(n), dtype=float)
    return robot.body_stiffness * k, robot.body_damping * c
