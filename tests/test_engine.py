"""The engine adapter against the engine itself: springs, contact forces, kinematics,
the plane, and the limits of PyBullet."""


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


def _contact_forces(world):
    """Per foot: the list of (contact point, force) in SI, from the engine's own contact
    report (normal force along the ground's normal, friction along its directions)."""
    per_foot = [[] for _ in range(world.n_legs)]
    for cp in pybullet.getContactPoints(bodyA=world.robot_id, physicsClientId=world.client):
        leg = world._link_to_foot.get(cp[3])
        assert leg is not None, "only feet may touch the ground here"
        xz = [0, 2]
        force = (cp[9] * np.array(cp[7])[xz] - cp[10] * np.array(cp[11])[xz]
                 - cp[12] * np.array(cp[13])[xz]) / U.force
        per_foot[leg].append((np.array(cp[5])[xz] / U.length, force))
    return per_foot


def _moment(about, point, force):
    """y component of (point − about) × force: the generalised force of a rotation
    about +y (our positive pitch and leg angles)."""
    r = point - about
    return r[1] * force[0] - r[0] * force[1]


@pytest.mark.parametrize("springs, dt", [("explicit", 2e-4), ("implicit", 1e-3)])
def test_measured_stiffness_of_every_spring_equals_its_constant(springs, dt, tmp_path):
    """Six legs stand with their hips splayed fore and aft (natural angles ±0.25–0.3 rad,
    held by friction) and their natural lengths graded from 9.5 to 8.5 mm, so every
    spring is loaded. At rest, each spring's force balances the external forces on the
    part it carries — gravity and the contact forces the engine reports, at their points
    of application: the leg spring carries its foot (along the leg), the leg-base spring
    its leg (moment about C_i), the pitch spring at T_j everything behind it (moment
    about T_j). k = load / deflection must equal the configured constant."""
    robot = RobotConfig(n_legs=6)
    sim = SimConfig(springs=springs, physics_dt=dt, control_dt=dt)
    hip_rest = np.array([0.3, -0.3, 0.25, -0.25, 0.3, -0.3])
    leg_rest = np.linspace(9.5e-3, 8.5e-3, 6)
    pose = JointCoordinates(root=np.array([0.0, 9.6e-3, 0.0]), pitch=np.zeros(5), hip=hip_rest,
                            leg=leg_rest)
    with make_world(tmp_path, robot=robot, sim=sim) as world:
        world.set_pose(pose)
        for _ in range(int(2.0 / dt)):
            world.step(hip_rest, leg_rest)
        q, qd = world.joint_state()
        per_foot = _contact_forces(world)
    assert np.abs(qd.leg).max() < 1e-9 and np.abs(qd.hip).max() < 1e-6, "not at rest"
    p = forward_kinematics(robot, q)
    g = np.array([0.0, -SimConfig().gravity])
    body_points = np.empty((13, 2))
    body_points[0::2], body_points[1::2] = p.r_t, p.r_c
    body_mass = np.where(np.arange(13) % 2 == 0, robot.mass_t, robot.mass_c)
    for i in range(6):
        foot_weight = robot.mass_foot * g
        axis = (p.r_l[i] - p.r_c[i]) / q.leg[i]
        load = sum(f for _, f in per_foot[i]) + foot_weight
        assert load @ axis / (q.leg[i] - leg_rest[i]) == pytest.approx(robot.leg_stiffness, rel=1e-6)
        torque = _moment(p.r_c[i], p.r_l[i], foot_weight) + sum(
            _moment(p.r_c[i], x, f) for x, f in per_foot[i])
        assert torque / (q.hip[i] - hip_rest[i]) == pytest.approx(robot.hip_stiffness, rel=1e-6)
    for j in range(1, 6):                                   # pitch joint at T_{j+1}
        pivot = p.r_t[j]
        torque = sum(_moment(pivot, body_points[k], body_mass[k] * g)
                     for k in range(2 * j, 13))
        for i in range(j, 6):
            torque += _moment(pivot, p.r_l[i], robot.mass_foot * g)
            torque += sum(_moment(pivot, x, f) for x, f in per_foot[i])
        assert abs(q.pitch[j - 1]) > 5e-4, "each pitch spring must be loaded"
        assert torque / q.pitch[j - 1] == pytest.approx(robot.body_stiffness, rel=1e-6)


def _standing_pose(robot, beta, l_bar):
    n = robot.n_legs
    length = np.full(n, l_bar + beta)
    root_z = length[0] + robot.foot_radius
    return JointCoordinates(root=np.array([0.0, root_z, 0.0]), pitch=np.zeros(n - 1),
                            hip=np.zeros(n), leg=length)


@pytest.mark.parametrize("springs, dt", [("explicit", 2e-4), ("implicit", 1e-3)])
def test_standing_robot_weight_is_carried_by_its_feet(springs, dt, tmp_path):
    """Every leg in stance at mid-stroke, natural angles held, 1 s: the feet carry the
    weight within 2 % and the body comes to rest.

    Rest tolerance: the support modes are over-damped (20 legs: ζ ≈ 1.5 for the body's
    vertical mode, ω ≈ 250 rad/s), so after 1 s any residual speed is solver noise; we
    require < 1e-5 m/s, 1/4500 of the walking speed (≈ 45 mm/s)."""
    robot = RobotConfig()
    pose = _standing_pose(robot, 1.0e-3, 8.0e-3)
    sim = SimConfig(springs=springs, physics_dt=dt, control_dt=dt)
    with make_world(tmp_path, robot=robot, sim=sim) as world:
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
