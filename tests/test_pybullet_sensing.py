"""The PyBullet adapter's sensing and terrain events read back from the engine
(mutation campaign, docs/testing.md): joint coordinates in SI from the engine's
millimetres, each foot's own contacts, penetration, a lost foot and a removed piece —
on a 4-legged robot, one physics step at most."""

import numpy as np
import pybullet
import pytest

from centipede.config import PybulletConfig, RobotConfig, SimConfig
from centipede.engine.pybullet_world import PybulletWorld
from centipede.kinematics import JointCoordinates, forward_kinematics
from centipede.units import ENGINE_UNITS as U
from terrains.model import GroundPiece, Terrain

N = 4
ROBOT = RobotConfig(n_legs=N)
TERRAIN = Terrain(
    pieces=(
        GroundPiece("left", -0.2, -0.03, 0.0, 0.01),
        GroundPiece("right", -0.03, 0.2, 0.0, 0.01),
    )
)


@pytest.fixture
def world(tmp_path):
    with PybulletWorld(ROBOT, SimConfig(), PybulletConfig(), TERRAIN, tmp_path / "r.urdf") as w:
        yield w


def standing(sink: float = 10e-6) -> JointCoordinates:
    """Straight legs 9.300, 9.302, 9.304, 9.306 mm long under a level body, the first
    foot ``sink`` (m) into the ground at z = 0 and each next one 2 µm deeper: every foot
    touches, each with its own load (all over the piece "right", x > −30 mm)."""
    leg = 9.3e-3 + 2e-6 * np.arange(N)
    return JointCoordinates(
        root=np.array([0.0, leg[0] + ROBOT.foot_radius - sink, 0.0]),
        pitch=np.zeros(N - 1),
        hip=np.zeros(N),
        leg=leg,
    )


def _contact_normals(w: PybulletWorld) -> tuple[np.ndarray, float]:
    """Summed normal force per foot (N) and the most negative distance (m), from the
    engine's own contact list."""
    normal = np.zeros(N)
    deepest = 0.0
    for cp in pybullet.getContactPoints(bodyA=w.robot_id, physicsClientId=w.client):
        leg = w._link_to_foot[cp[3]]
        normal[leg] += cp[9] / U.force
        deepest = min(deepest, cp[8] / U.length)
    return normal, deepest


def test_joint_state_is_the_pose_in_si_with_every_role_in_place(world):
    q0 = JointCoordinates(
        root=np.array([1e-3, 0.02, 0.01]),
        pitch=np.array([0.02, -0.03, 0.04]),
        hip=np.array([0.1, -0.2, 0.3, -0.4]),
        leg=np.array([9e-3, 9.1e-3, 9.2e-3, 9.3e-3]),
    )
    world.set_pose(q0)
    q, v = world.joint_state()
    for role in ("root", "pitch", "hip", "leg"):
        np.testing.assert_allclose(getattr(q, role), getattr(q0, role), rtol=1e-12, atol=1e-15)
        np.testing.assert_array_equal(getattr(v, role), 0.0)
    # the engine holds millimetres for lengths, radians for angles
    states = pybullet.getJointStates(world.robot_id, world._all, physicsClientId=world.client)
    raw = np.array([s[0] for s in states])
    lay = world.layout
    np.testing.assert_allclose(raw[lay.leg], q0.leg * U.length, rtol=1e-12)
    np.testing.assert_allclose(raw[lay.root[:2]], q0.root[:2] * U.length, rtol=1e-12)
    np.testing.assert_allclose(raw[lay.hip], q0.hip, rtol=1e-12)
    assert world.joint_state() is world.joint_state()  # one read per engine state
    pybullet.resetJointState(
        world.robot_id, int(lay.leg[0]), 5.0, 250.0, physicsClientId=world.client
    )
    world.step(q0.hip, q0.leg)  # a new state: read again (velocities in m/s)
    engine_leg, engine_rate = pybullet.getJointState(
        world.robot_id, int(lay.leg[0]), physicsClientId=world.client
    )[:2]
    q, v = world.joint_state()
    assert q.leg[0] == pytest.approx(engine_leg / U.length, rel=1e-12)
    assert v.leg[0] == pytest.approx(engine_rate / U.length, rel=1e-12) and v.leg[0] > 0.1


def test_contacts_read_each_foot_s_own_contacts_and_the_deepest_penetration(world):
    world.set_pose(standing())
    world.step(standing().hip, standing().leg)
    reading = world.contacts(world.pose())
    normal, deepest = _contact_normals(world)
    assert (normal > 0).all() and np.unique(normal).size == N
    np.testing.assert_allclose(reading.foot, normal, rtol=1e-12)
    np.testing.assert_array_equal(reading.body, np.zeros(2 * N + 1))
    assert reading.max_penetration == pytest.approx(-deepest, rel=1e-12) and deepest < 0
    assert world.engine_warning() is None


def test_the_deepest_contact_is_named_with_its_piece_and_place(world):
    """`standing` sinks each foot 2 µm deeper than the one in front, so the deepest is
    L_4, on the piece "right"; its depth is the reading's penetration, and the contact
    point lies under foot 4's centre (x within 1 µm) at the ground's top (z = −depth to
    1 µm: Bullet's point on the robot is the sphere's lowest point)."""
    world.set_pose(standing())
    world.step(standing().hip, standing().leg)
    reading = world.contacts(world.pose())
    deepest = world.deepest_contact()
    assert (deepest.point, deepest.piece) == ("L_4", "right")
    assert deepest.depth == pytest.approx(reading.max_penetration, rel=1e-12)
    assert deepest.x == pytest.approx(world.pose().r_l[3, 0], abs=1e-6)
    assert deepest.z == pytest.approx(-deepest.depth, abs=1e-6)
    assert "at L_4 in piece 'right' (x = " in deepest.describe()


def test_no_contact_has_no_deepest_contact(world):
    world.set_pose(standing(sink=-1e-3))
    world.step(standing().hip, standing().leg)
    assert world.deepest_contact() is None


def test_no_contact_reads_zero_everywhere(world):
    world.set_pose(standing(sink=-0.01))
    world.step(standing().hip, standing().leg)
    reading = world.contacts(world.pose())
    assert reading.max_penetration == 0.0
    assert not reading.foot.any() and not reading.body.any()
    assert reading.foot.shape == (N,) and reading.body.shape == (2 * N + 1,)


def test_a_lost_foot_touches_nothing_and_the_others_still_do(world):
    world.lose_leg(2)
    world.set_pose(standing())
    world.step(standing().hip, standing().leg)
    foot = world.contacts(world.pose()).foot
    assert foot[2] == 0.0 and (np.delete(foot, 2) > 0).all()


def test_a_removed_piece_is_felt_again_once_restored(world):
    pose = standing()
    world.remove_piece("right")
    world.set_pose(pose)
    world.step(pose.hip, pose.leg)
    assert not world.contacts(world.pose()).foot.any()
    world.restore_piece("right", 0.0)
    world.set_pose(pose)
    world.step(pose.hip, pose.leg)
    assert (world.contacts(world.pose()).foot > 0).all()
    position, orientation = pybullet.getBasePositionAndOrientation(
        world.ground_ids["right"], physicsClientId=world.client
    )
    np.testing.assert_allclose(position, [0.085 * U.length, 0.0, -0.005 * U.length], rtol=1e-12)
    assert orientation == (0.0, 0.0, 0.0, 1.0)


def test_two_worlds_in_one_process_keep_their_own_pieces(tmp_path):
    """Each world talks to its own client: removing and restoring a piece in the
    second world (client ≠ 0) changes that world only."""
    make = lambda k: PybulletWorld(  # noqa: E731
        ROBOT, SimConfig(), PybulletConfig(), TERRAIN, tmp_path / f"r{k}.urdf"
    )
    with make(0) as first, make(1) as second:
        assert first.client != second.client
        second.remove_piece("right")
        pose = standing()
        for w in (first, second):
            w.set_pose(pose)
            w.step(pose.hip, pose.leg)
        assert (first.contacts(first.pose()).foot > 0).all()
        assert not second.contacts(second.pose()).foot.any()
        second.restore_piece("right", 1e-3)  # 1 mm higher, in the second world only
        for w in (first, second):
            position, _ = pybullet.getBasePositionAndOrientation(
                w.ground_ids["right"], physicsClientId=w.client
            )
            assert position[2] == pytest.approx((-0.005 + (w is second) * 1e-3) * U.length)


def test_pose_is_the_kinematics_of_the_joint_positions_once_per_state(world):
    q0 = standing(sink=-0.01)
    world.set_pose(q0)
    expected = forward_kinematics(ROBOT, world.joint_state()[0])
    pose = world.pose()
    np.testing.assert_array_equal(pose.r_l, expected.r_l)
    np.testing.assert_array_equal(pose.r_c, expected.r_c)
    assert world.pose() is pose  # computed once per engine state
    world.step(q0.hip, q0.leg)  # falling: a new state, a new pose
    assert world.pose() is not pose
    np.testing.assert_array_equal(
        world.pose().r_t, forward_kinematics(ROBOT, world.joint_state()[0]).r_t
    )


def test_a_lost_leg_in_the_second_world_only(tmp_path):
    make = lambda k: PybulletWorld(  # noqa: E731
        ROBOT, SimConfig(), PybulletConfig(), TERRAIN, tmp_path / f"r{k}.urdf"
    )
    with make(0) as first, make(1) as second:
        second.lose_leg(0)
        pose = standing()
        for w in (first, second):
            w.set_pose(pose)
            w.step(pose.hip, pose.leg)
        assert (first.contacts(first.pose()).foot > 0).all()
        foot = second.contacts(second.pose()).foot
        assert foot[0] == 0.0 and (foot[1:] > 0).all()


def test_a_body_point_on_a_seam_gets_the_sum_of_its_contacts(tmp_path):
    """A 2-leg robot lies on 5 mm blocks under T_1 and T_3 and on two blocks meeting
    0.1 mm from T_2 (legs at their shortest, feet in the air): T_2's sphere touches
    both, and its reading is the sum of the two contacts' normal forces, exactly.
    Bullet puts the load on one of them (measured 1393.4 and 0.0 engine units, the
    loaded one reported first), so "the last contact wins" reads 0 here."""
    n = 2
    robot = RobotConfig(n_legs=n)
    pieces = [GroundPiece("ground", -0.1, 0.1, 0.0, 0.01)]
    pieces += [
        GroundPiece(f"block_{k}", -4e-3 * k - 0.5e-3, -4e-3 * k + 0.5e-3, 5e-3, 5e-3)
        for k in (0, 2)
    ]
    pieces += [
        GroundPiece("seam_a", -4.5e-3, -4.1e-3, 5e-3, 5e-3),
        GroundPiece("seam_b", -4.1e-3, -3.5e-3, 5e-3, 5e-3),
    ]
    pose = JointCoordinates(
        root=np.array([0.0, 5.5e-3 + 1e-5, 0.0]),
        pitch=np.zeros(n - 1),
        hip=np.zeros(n),
        leg=np.full(n, robot.leg_length_min),
    )
    with PybulletWorld(
        robot, SimConfig(), PybulletConfig(), Terrain(tuple(pieces)), tmp_path / "r.urdf"
    ) as w:
        w.set_pose(pose)
        for _ in range(2000):
            w.step(pose.hip, pose.leg)
        reading = w.contacts(w.pose())
        t2 = w.pose().r_t[1]
        on_t2 = [
            cp
            for cp in pybullet.getContactPoints(bodyA=w.robot_id, physicsClientId=w.client)
            if np.hypot(cp[5][0] / U.length - t2[0], cp[5][2] / U.length - t2[1]) < 1e-3
        ]
    names = {w.ground_ids[p]: p for p in ("seam_a", "seam_b")}
    assert sorted(names.get(cp[2]) for cp in on_t2) == ["seam_a", "seam_b"]
    assert sum(cp[9] for cp in on_t2) > 0
    assert reading.body[2] == pytest.approx(sum(cp[9] for cp in on_t2) / U.force, rel=1e-12)
    assert not reading.foot.any()


def test_joint_state_of_the_second_world_is_its_own(tmp_path):
    make = lambda k: PybulletWorld(  # noqa: E731
        ROBOT, SimConfig(), PybulletConfig(), TERRAIN, tmp_path / f"r{k}.urdf"
    )
    with make(0) as first, make(1) as second:
        first.set_pose(standing(sink=-0.01))
        second.set_pose(standing(sink=-0.02))
        assert second.joint_state()[0].root[1] - first.joint_state()[0].root[1] == pytest.approx(
            0.01, rel=1e-9
        )
