"""The MuJoCo adapter's sensing and terrain events read back from the compiled model
and data (mutation campaign, docs/testing.md): which buffer each call reads or writes,
exactly, on a 4-legged robot — no walking, a few ms of simulated time at most."""

import mujoco
import numpy as np
import pytest

from centipede.config import MujocoConfig, RobotConfig, SimConfig
from centipede.engine.mujoco_world import MujocoWorld
from centipede.kinematics import JointCoordinates
from terrains.model import GroundPiece, Terrain

N = 4
ROBOT = RobotConfig(n_legs=N)
PIECES = Terrain(
    pieces=(
        GroundPiece("left", -0.2, -0.03, 0.0, 0.01),
        GroundPiece("right", -0.03, 0.2, 0.0, 0.01),
    )
)


def world(terrain: Terrain = PIECES) -> MujocoWorld:
    return MujocoWorld(ROBOT, SimConfig(), MujocoConfig(), terrain)


def pose(height: float = 0.02) -> JointCoordinates:
    """Distinct values for every joint, so that a role read from the wrong slice shows."""
    return JointCoordinates(
        root=np.array([1e-3, height, 0.01]),
        pitch=np.array([0.02, -0.03, 0.04]),
        hip=np.array([0.1, -0.2, 0.3, -0.4]),
        leg=np.array([9e-3, 9.1e-3, 9.2e-3, 9.3e-3]),
    )


def standing(sink: float = 10e-6) -> JointCoordinates:
    """Straight legs 9.300, 9.302, 9.304, 9.306 mm long under a level body, set so that
    the first foot sinks ``sink`` (m) into the ground at z = 0 and each next one 2 µm
    deeper: every foot touches, each with its own load."""
    leg = 9.3e-3 + 2e-6 * np.arange(N)
    return JointCoordinates(
        root=np.array([0.0, leg[0] + ROBOT.foot_radius - sink, 0.0]),
        pitch=np.zeros(N - 1),
        hip=np.zeros(N),
        leg=leg,
    )


def _geom(w: MujocoWorld, name: str) -> int:
    return mujoco.mj_name2id(w.model, mujoco.mjtObj.mjOBJ_GEOM, name)


def test_joint_state_reads_every_role_from_its_own_slice_as_copies():
    w = world()
    q0 = pose()
    w.set_pose(q0)
    q, v = w.joint_state()
    for role in ("root", "pitch", "hip", "leg"):
        np.testing.assert_array_equal(getattr(q, role), getattr(q0, role))
        np.testing.assert_array_equal(getattr(v, role), np.zeros_like(getattr(q0, role)))
    w.data.qpos[:] = 0.0  # the engine's buffer changes: what was read does not
    np.testing.assert_array_equal(q.hip, q0.hip)
    w.data.qvel[3] = 2.5  # hip_1's velocity, read after the next step
    w.advance(0)
    assert w.joint_state()[1].hip[0] == 2.5 and w.joint_state()[1].leg[0] == 0.0


def test_command_writes_angular_velocities_then_lengths_and_clamps_the_angle():
    w = world()
    lim = ROBOT.hip_angle_limit
    omega = np.array([1.0, -2.0, 3.0, -4.0])
    length = np.array([8e-3, 8.5e-3, 9e-3, 9.5e-3])
    w.command(omega, length, np.array([2 * lim, -2 * lim, 0.5, lim]))
    np.testing.assert_array_equal(w.data.ctrl, np.concatenate([omega, length]))
    np.testing.assert_array_equal(w.data.act, [lim, -lim, 0.5, lim])
    w.command(np.zeros(N), length)  # no angle given: the natural angle stays
    np.testing.assert_array_equal(w.data.act, [lim, -lim, 0.5, lim])
    np.testing.assert_array_equal(w.natural_angle(), [lim, -lim, 0.5, lim])


def test_stiffness_and_damping_of_every_degree_of_freedom():
    """Per dof (root x, z, pitch, then hip_i, leg_i, pitch_i+1): the hip and leg
    actuators' gains and the pitch springs, the hinge and slide dampers."""
    k, c = world().stiffness_damping()
    r = ROBOT
    per_segment_k = [r.hip_stiffness, r.leg_stiffness, r.body_stiffness]
    per_segment_c = [r.hip_damping, r.leg_damping, r.body_damping]
    np.testing.assert_array_equal(k, [0.0, 0.0, 0.0, *per_segment_k * (N - 1), *per_segment_k[:2]])
    np.testing.assert_array_equal(c, [0.0, 0.0, 0.0, *per_segment_c * (N - 1), *per_segment_c[:2]])


def test_the_deepest_contact_is_named_with_its_piece_and_place():
    """`standing` sinks each foot 2 µm deeper than the one in front, so the deepest is
    L_4, on the piece "right"; its depth is the reading's penetration, and the contact
    point (MuJoCo's: half-way through the overlap) lies under foot 4's centre (x within
    1 µm) at z = −depth/2 (to 1 µm)."""
    w = world()
    w.set_pose(standing())
    w.advance(1)
    reading = w.contacts(w.pose())
    deepest = w.deepest_contact()
    assert (deepest.point, deepest.piece) == ("L_4", "right")
    assert deepest.depth == reading.max_penetration
    assert deepest.x == pytest.approx(w.pose().r_l[3, 0], abs=1e-6)
    assert deepest.z == pytest.approx(-deepest.depth / 2, abs=1e-6)
    w.set_pose(standing(sink=-1e-3))
    w.advance(1)
    assert w.deepest_contact() is None


def test_contacts_read_each_foot_s_own_sensor_and_the_deepest_penetration():
    """The robot set down with its feet 10–16 µm into the ground (`standing`): each
    foot's sensor is the normal force of its own contacts (MuJoCo's contact list), the
    body reads 0, and the penetration is the deepest contact's."""
    w = world()
    w.set_pose(standing())
    w.advance(1)
    reading = w.contacts(w.pose())
    normal = np.zeros(N)
    f6 = np.zeros(6)
    names = [f"L_{i}" for i in range(1, N + 1)]
    for k in range(w.data.ncon):
        con = w.data.contact[k]
        mujoco.mj_contactForce(w.model, w.data, k, f6)
        for g in (con.geom1, con.geom2):
            name = mujoco.mj_id2name(w.model, mujoco.mjtObj.mjOBJ_GEOM, g)
            if name in names:
                normal[names.index(name)] += f6[0]
    assert (normal > 0).all(), "every foot should touch"
    assert np.unique(normal).size == N, "the feet should carry different loads"
    np.testing.assert_allclose(reading.foot, normal, rtol=1e-9)
    np.testing.assert_array_equal(reading.body, np.zeros(2 * N + 1))
    deepest = -w.data.contact.dist[: w.data.ncon].min()
    assert reading.max_penetration == deepest and deepest > 0


def test_no_contact_reads_zero_everywhere():
    w = world()
    w.set_pose(standing(sink=-0.01))  # 1 cm in the air
    reading = w.contacts(w.pose())
    assert w.data.ncon == 0 and reading.max_penetration == 0.0
    assert not reading.foot.any() and not reading.body.any()
    assert reading.foot.shape == (N,) and reading.body.shape == (2 * N + 1,)


def test_engine_warning_names_the_new_warning_once():
    w = world()
    assert w.engine_warning() is None
    w.data.warning.number[4] += 1  # mjWARN_BADQVEL
    w.data.warning.lastinfo[4] = 7
    assert w.engine_warning() == (
        "MuJoCo warning mjWARN_BADQVEL (info 7): the engine reset or clipped its state"
    )
    assert w.engine_warning() is None  # already reported
    w.data.warning.number[[2, 5]] += 1
    assert w.engine_warning().startswith("MuJoCo warning mjWARN_CNSTRFULL (info 0)")
    assert w.engine_warning() is None


def test_lose_leg_switches_off_that_foot_only():
    w = world()
    w.lose_leg(1)
    contype = {i: int(w.model.geom_contype[_geom(w, f"L_{i}")]) for i in range(1, N + 1)}
    affinity = {i: int(w.model.geom_conaffinity[_geom(w, f"L_{i}")]) for i in range(1, N + 1)}
    assert contype == {1: 2, 2: 0, 3: 2, 4: 2} and affinity == {1: 1, 2: 0, 3: 1, 4: 1}


def test_a_removed_piece_collides_with_nothing_and_comes_back_at_its_new_top():
    w = world()
    g = _geom(w, "ground:right")
    other = _geom(w, "ground:left")
    w.remove_piece("right")
    assert (w.model.geom_contype[g], w.model.geom_conaffinity[g]) == (0, 0)
    assert (w.model.geom_contype[other], w.model.geom_conaffinity[other]) == (1, 2)
    w.restore_piece("right", 2e-3)
    assert (w.model.geom_contype[g], w.model.geom_conaffinity[g]) == (1, 2)
    # centred on its extent, its top (centre + half the thickness) at 2 mm
    np.testing.assert_allclose(w.model.geom_pos[g], [0.085, 0.0, 2e-3 - 0.005], rtol=1e-12)
    # the data are brought up to date at once: the geom's world position is the new one
    np.testing.assert_allclose(w.data.geom_xpos[g], [0.085, 0.0, -3e-3], rtol=1e-12)


@pytest.mark.parametrize("removed", [False, True])
def test_feet_over_a_removed_piece_feel_nothing(removed):
    """All four feet stand over "right" (x > −30 mm): removed, the robot falls through."""
    w = world()
    if removed:
        w.remove_piece("right")
    w.set_pose(standing())
    w.advance(1)
    feel = w.contacts(w.pose()).foot
    assert (feel > 0).all() if not removed else not feel.any()


@pytest.mark.parametrize("steps", [0, 1, 3])
def test_advance_takes_exactly_the_steps_asked(steps):
    w = world()
    w.set_pose(pose())
    q = w.joint_state()
    w.advance(steps)
    assert w.data.time == pytest.approx(steps * MujocoConfig().physics_dt, rel=1e-12)
    assert (w.joint_state() is q) is False  # read again after any advance
