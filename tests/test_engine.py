"""The engine adapter against the engine itself: springs, contact forces, kinematics,
the plane, and the limits of PyBullet."""

from dataclasses import replace

import numpy as np
import pybullet
import pytest

from centipede.config import RobotConfig, SimConfig, max_legs
from centipede.engine import PybulletWorld, UnstableStepError
from centipede.engine.urdf import robot_urdf, total_mass
from centipede.kinematics import JointCoordinates, forward_kinematics
from centipede.units import ENGINE_UNITS as U
from terrains import build_terrain
from terrains.config import TerrainConfig


def make_world(tmp_path, robot=None, sim=None, terrain=None) -> PybulletWorld:
    robot = robot or RobotConfig()
    sim = sim or SimConfig()
    terrain = build_terrain(terrain or TerrainConfig())
    return PybulletWorld(robot, sim, terrain, tmp_path / "robot.urdf")


def engine_q(world):
    states = pybullet.getJointStates(world.robot_id, list(range(len(world.layout.names))),
                                     physicsClientId=world.client)
    return [s[0] for s in states]


def test_measured_stiffness_of_every_spring_equals_its_constant(tmp_path):
    """Hold the head segment still in the air, pre-load every spring with gravity (and
    an offset rest angle at each leg base), let it come to rest, and read the torque the
    engine's own inverse dynamics says each joint must supply: at equilibrium that is
    the spring's torque, so k = −τ / (q − q_rest) for every spring."""
    robot = RobotConfig(n_legs=3)
    terrain = TerrainConfig(top=-1.0)       # ground a metre below: no contact
    with make_world(tmp_path, robot=robot, terrain=terrain) as world:
        lay = world.layout
        n = robot.n_legs
        hip_rest = np.array([0.4, -0.3, 0.2])
        leg_rest = np.full(n, 8.0e-3)
        world.set_pose(JointCoordinates(root=np.array([0.0, 0.05, 0.0]), pitch=np.zeros(n - 1),
                                        hip=hip_rest, leg=leg_rest))
        pybullet.setJointMotorControlArray(world.robot_id, lay.root.tolist(),
                                           pybullet.VELOCITY_CONTROL, targetVelocities=[0.0] * 3,
                                           forces=[1e12] * 3, physicsClientId=world.client)
        for _ in range(int(3.0 / world.sim.physics_dt)):
            world.step(hip_rest, leg_rest)
        q = engine_q(world)
        tau = np.array(pybullet.calculateInverseDynamics(world.robot_id, q, [0.0] * len(q),
                                                         [0.0] * len(q),
                                                         physicsClientId=world.client))
        q = np.array(q)
        checks = [
            (lay.pitch, np.zeros(n - 1), robot.body_stiffness, U.angular_stiffness),
            (lay.hip, hip_rest, robot.hip_stiffness, U.angular_stiffness),
            (lay.leg, leg_rest * U.length, robot.leg_stiffness, U.linear_stiffness),
        ]
        for joints, rest, k_config, factor in checks:
            deflection = q[joints] - rest
            assert np.all(np.abs(deflection) > 1e-5), "each spring must be loaded"
            k_measured = U.to_si(-tau[joints] / deflection, factor)
            np.testing.assert_allclose(k_measured, k_config, rtol=1e-3)


def _standing_pose(robot, beta, l_bar):
    n = robot.n_legs
    length = np.full(n, l_bar + beta)
    root_z = length[0] + robot.foot_radius
    return JointCoordinates(root=np.array([0.0, root_z, 0.0]), pitch=np.zeros(n - 1),
                            hip=np.zeros(n), leg=length)


def test_standing_robot_weight_is_carried_by_its_feet(tmp_path):
    """Every leg in stance at mid-stroke, natural angles held, 1 s: the feet carry the
    weight within 2 % and the body comes to rest.

    Rest tolerance: the support modes are over-damped (20 legs: ζ ≈ 1.7 for the body's
    vertical mode, ω ≈ 210 rad/s), so after 1 s any residual speed is solver noise; we
    require < 1e-5 m/s, 1/4500 of the walking speed (≈ 45 mm/s)."""
    robot = RobotConfig()
    pose = _standing_pose(robot, 1.0e-3, 8.0e-3)
    with make_world(tmp_path, robot=robot) as world:
        world.set_pose(pose)
        for _ in range(int(1.0 / world.sim.physics_dt)):
            world.step(pose.hip, pose.leg)
        q, qd = world.joint_state()
        contact = world.contacts(forward_kinematics(robot, q))
    weight = total_mass(robot) * SimConfig().gravity
    assert contact.foot.sum() == pytest.approx(weight, rel=0.02)
    assert np.all(contact.body == 0.0)
    assert np.all(contact.foot > 0.0)
    speeds = np.concatenate([qd.root[:2], qd.leg, qd.hip * robot.leg_length_max,
                             qd.pitch * robot.t_to_c])
    assert np.max(np.abs(speeds)) < 1e-5


def test_explicit_step_that_would_explode_is_refused(tmp_path):
    with make_world(tmp_path, sim=SimConfig(physics_dt=6e-4)) as world:
        world.set_pose(_standing_pose(world.robot, 1e-3, 8e-3))
        with pytest.raises(UnstableStepError, match="sim.physics_dt = 0.0006"):
            world.check_step_stable()
    with make_world(tmp_path) as world:
        world.set_pose(_standing_pose(world.robot, 1e-3, 8e-3))
        assert world.check_step_stable() <= 1.0 + 1e-6


def test_largest_robot_works_and_the_next_one_breaks_the_engine(tmp_path):
    """41 legs (125 joints) is the largest robot PyBullet's state queries accept; the
    config refuses 42 (test_config), and this shows why."""
    n = max_legs()
    robot = RobotConfig(n_legs=n)
    with make_world(tmp_path, robot=robot) as world:
        world.set_pose(_standing_pose(robot, 1e-3, 8e-3))
        for _ in range(10):
            world.step(np.zeros(n), np.full(n, 9e-3))
        q, _ = world.joint_state()
        assert q.leg.shape == (n,)
    client = pybullet.connect(pybullet.DIRECT)
    try:
        path = tmp_path / "big.urdf"
        path.write_text(robot_urdf(RobotConfig(n_legs=n + 1)))
        body = pybullet.loadURDF(str(path), useFixedBase=True, physicsClientId=client)
        joints = list(range(pybullet.getNumJoints(body, physicsClientId=client)))
        assert len(joints) == 128
        with pytest.raises(pybullet.error):
            pybullet.getJointStates(body, joints, physicsClientId=client)
    finally:
        pybullet.disconnect(client)
