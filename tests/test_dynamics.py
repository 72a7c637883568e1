"""The numpy mass matrix equals PyBullet's, and the implicit springs hold a long step."""

import numpy as np
import pybullet
import pytest

from centipede.config import RobotConfig, SimConfig
from centipede.dynamics import MassMatrix
from centipede.engine import PybulletWorld
from centipede.kinematics import BodyPose, JointCoordinates, forward_kinematics
from centipede.units import ENGINE_UNITS as U
from terrains import build_terrain
from terrains.config import TerrainConfig


@pytest.mark.parametrize("n_legs", [2, 7, 20])
def test_mass_matrix_matches_the_engine(n_legs, tmp_path):
    robot = RobotConfig(n_legs=n_legs)
    rng = np.random.default_rng(n_legs)
    q = JointCoordinates(root=np.array([0.01, 0.009, 0.2]), pitch=rng.normal(0, 0.2, n_legs - 1),
                         hip=rng.normal(0, 0.4, n_legs), leg=rng.uniform(6e-3, 10e-3, n_legs))
    with PybulletWorld(robot, SimConfig(), build_terrain(TerrainConfig()),
                       tmp_path / "r.urdf") as world:
        engine = np.array(pybullet.calculateMassMatrix(
            world.robot_id, world._to_engine_vector(q).tolist(), physicsClientId=world.client))
        lay = world.layout
        order = np.concatenate([lay.root, lay.pitch, lay.hip, lay.leg])
    pose = forward_kinematics(robot, q)
    m = MassMatrix(n_legs, robot.mass_t * U.mass, robot.mass_c * U.mass, robot.mass_foot * U.mass,
                   robot.body_radius * U.length, robot.foot_radius * U.length)
    scaled = BodyPose(r_t=pose.r_t * U.length, r_c=pose.r_c * U.length, r_l=pose.r_l * U.length,
                      psi=pose.psi, x_l=pose.x_l * U.length)
    ours = m(scaled, pose.psi + q.hip)
    # double precision on both sides: agreement to rounding of the largest entry
    np.testing.assert_allclose(ours, engine[np.ix_(order, order)], rtol=0,
                               atol=1e-12 * np.abs(engine).max())


def test_implicit_springs_hold_a_step_the_explicit_ones_cannot(tmp_path):
    """A robot in the air, every spring kicked off its rest position, 1 ms steps: the
    explicit step is refused (it would amplify its fastest mode), the implicit one
    brings the robot to rest."""
    robot = RobotConfig(n_legs=8)
    terrain = build_terrain(TerrainConfig(top=-1.0))
    rng = np.random.default_rng(0)
    kicked = JointCoordinates(root=np.array([0.0, 0.05, 0.0]), pitch=rng.normal(0, 0.1, 7),
                              hip=rng.normal(0, 0.3, 8), leg=rng.uniform(7e-3, 9e-3, 8))
    rest_hip, rest_leg = np.zeros(8), np.full(8, 8e-3)
    explicit = SimConfig(physics_dt=1e-3, control_dt=1e-3, gravity=1e-9)
    with PybulletWorld(robot, explicit, terrain, tmp_path / "a.urdf") as world:
        world.set_pose(kicked)
        with pytest.raises(Exception, match="too long for the explicit springs"):
            world.check_step_stable()
    implicit = SimConfig(physics_dt=1e-3, control_dt=1e-3, gravity=1e-9, springs="implicit")
    with PybulletWorld(robot, implicit, terrain, tmp_path / "b.urdf") as world:
        world.set_pose(kicked)
        for _ in range(2000):
            world.step(rest_hip, rest_leg)
        q, qd = world.joint_state()
    assert np.abs(qd.hip).max() < 1e-6 and np.abs(qd.leg).max() < 1e-9
    np.testing.assert_allclose(q.hip, rest_hip, atol=1e-6)
    np.testing.assert_allclose(q.leg, rest_leg, atol=1e-9)
    np.testing.assert_allclose(q.pitch, 0.0, atol=1e-6)
