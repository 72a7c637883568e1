"""The MuJoCo adapter against MuJoCo itself: springs, sensing, the plane, the step
bound, engine warnings, and robots as long as real centipedes."""

from dataclasses import replace

import mujoco
import numpy as np
import pytest
from conftest import compose_config
from spring_statics import HIP_REST, LEG_REST, N_LEGS, POSE, PROFILE, assert_springs_balance

from centipede.config import MujocoConfig, RobotConfig, SimConfig
from centipede.engine import UnstableStepError
from centipede.engine.mujoco_world import MujocoWorld, root_segment
from centipede.engine.robot_model import total_mass
from centipede.initial_state import random_initial_state
from centipede.kinematics import JointCoordinates, forward_kinematics
from centipede.simulation import run
from terrains import build_terrain
from terrains.config import TerrainConfig
from terrains.model import GroundPiece, Terrain


def make_world(robot=None, terrain=None, **settings) -> MujocoWorld:
    """A MuJoCo world of ``robot`` on ``terrain`` (a `Terrain`, default flat ground)."""
    return MujocoWorld(
        robot or RobotConfig(),
        SimConfig(),
        MujocoConfig(**settings),
        terrain or build_terrain(TerrainConfig()),
    )


def contact_forces(world: MujocoWorld) -> tuple[list, np.ndarray]:
    """Per foot, the list of (contact point (x, z) m, force on the foot (x, z) N) from
    MuJoCo's own contact report (`mj_contactForce`, normal and friction, rotated out of
    the contact frame), and the summed normal force per foot."""
    m, d = world.model, world.data
    per_foot = [[] for _ in range(world.n_legs)]
    normal = np.zeros(world.n_legs)
    f6 = np.zeros(6)
    for k in range(d.ncon):
        c = d.contact[k]
        mujoco.mj_contactForce(m, d, k, f6)
        names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) for g in (c.geom1, c.geom2)]
        assert sum(name.startswith("ground:") for name in names) == 1, names
        foot = next(name for name in names if not name.startswith("ground:"))
        assert foot.startswith("L_"), "only feet may touch the ground here"
        # the force acts on geom2 along the frame's normal (geom1 → geom2)
        sign = 1.0 if names[1] == foot else -1.0
        force = sign * (c.frame.reshape(3, 3).T @ f6[:3])
        i = int(foot[2:]) - 1
        per_foot[i].append((c.pos[[0, 2]].copy(), force[[0, 2]]))
        normal[i] += f6[0]
    return per_foot, normal


@pytest.mark.parametrize("profile", [[], PROFILE], ids=["uniform", "profile"])
@pytest.mark.parametrize(
    "cone, impratio, rel",
    [("pyramidal", 1.0, 1e-6), (MujocoConfig().cone, MujocoConfig().impratio, 1e-3)],
)
def test_measured_stiffness_of_every_spring_equals_its_constant(cone, impratio, rel, profile):
    """The static measurement of the PyBullet adapter (`spring_statics`), with MuJoCo's
    own contact forces: every spring's k = load / deflection equals its constant.

    Four seconds of standing: MuJoCo's soft friction lets the splayed feet creep slowly
    (at 2 s the hips still turn at 7e-7 rad/s and the balance holds to 1e-5 only). With
    pyramidal cones and friction as soft as the normal force (impratio 1) the robot then
    rests and the balance holds to 1e-7 (asserted: 1e-6); elliptic cones at impratio 1
    hold it to 1e-5. The defaults (elliptic, impratio 10: friction ten times stiffer,
    `MujocoConfig.impratio`) leave the held feet chattering at ≈ 2 µm/s and the balance
    of the last step holds to 1e-3 (measured 2e-4). The springs are the same elements
    whatever the friction, so the first case is the measurement of their constants.
    With a ``robot.body_stiffness_profile`` each pitch joint has its own constant."""
    robot = RobotConfig(n_legs=N_LEGS, body_stiffness_profile=profile)
    world = make_world(robot, physics_dt=2.5e-4, cone=cone, impratio=impratio)
    world.set_pose(POSE, HIP_REST, LEG_REST)
    world.advance(round(4.0 / world.engine_cfg.physics_dt))
    q, qd = world.joint_state()
    per_foot, _ = contact_forces(world)
    rest = 1e-8 if impratio == 1.0 else 1e-5  # m/s: 2e-7 (2e-4) of walking speed
    assert np.abs(qd.leg).max() < rest and np.abs(qd.hip).max() < 100 * rest, "not at rest"
    assert_springs_balance(robot, SimConfig().gravity, q, per_foot, rel=rel)


def test_rts_natural_angle_integrates_the_command_and_stops_at_the_limit():
    """The intvelocity actuator is the RTS of eq. (1): its natural angle advances by
    ω·t (to rounding) and stays at ±hip_angle_limit once it gets there."""
    robot = RobotConfig(n_legs=4)
    world = make_world(robot)
    world.set_pose(
        JointCoordinates(
            root=np.array([0.0, 0.02, 0.0]),
            pitch=np.zeros(3),
            hip=np.zeros(4),
            leg=np.full(4, 8e-3),
        )
    )
    omega = np.array([5.0, -5.0, 15.0, 0.0])
    world.command(omega, np.full(4, 8e-3))
    steps = 40
    world.advance(steps)
    t = steps * world.engine_cfg.physics_dt
    np.testing.assert_allclose(world.natural_angle(), omega * t, rtol=1e-12, atol=1e-15)
    world.advance(round(1.0 / world.engine_cfg.physics_dt))
    lim = robot.hip_angle_limit
    np.testing.assert_array_equal(world.natural_angle(), [lim, -lim, lim, 0.0])


def test_standing_robot_weight_is_carried_by_its_feet():
    """Twenty legs at mid-stroke, 1 s: the touch sensors carry the weight within 0.1 %
    (a soft contact at rest transmits exactly the load; the margin is the residual
    motion), the body touches nothing, and the feet sink into the soft contact (measured
    2.2 µm on 20 feet; 8–13 µm on the ≈ 5 feet of a walking gait) but by less than 5 % of
    their radius (15 µm): a foot stands on the ground, not in it."""
    robot = RobotConfig()
    n = robot.n_legs
    length = np.full(n, 9e-3)
    pose = JointCoordinates(
        root=np.array([0.0, length[0] + robot.foot_radius, 0.0]),
        pitch=np.zeros(n - 1),
        hip=np.zeros(n),
        leg=length,
    )
    world = make_world(robot)
    world.set_pose(pose)
    world.advance(round(1.0 / world.engine_cfg.physics_dt))
    q, qd = world.joint_state()
    contact = world.contacts(forward_kinematics(robot, q))
    assert contact.foot.sum() == pytest.approx(total_mass(robot) * SimConfig().gravity, rel=1e-3)
    assert np.all(contact.body == 0.0) and np.all(contact.foot > 0.0)
    assert 0.0 < contact.max_penetration < 0.05 * robot.foot_radius
    assert np.max(np.abs(np.concatenate([qd.root[:2], qd.leg]))) < 1e-5


def test_sensed_force_of_a_foot_is_the_sum_of_its_contacts_also_on_a_seam():
    """The touch sensors (computed in C) equal MuJoCo's contact list summed per foot,
    with every foot on one ground piece and with feet standing on the seam between two
    pieces at the same height (two contacts each): N_i is their sum, not one of them."""
    robot = RobotConfig(n_legs=6)
    n, seg = robot.n_legs, robot.t_to_c + robot.c_to_t
    # level pieces whose seams lie under every foot (x_L = 0, below C_i)
    seams = -robot.t_to_c - seg * np.arange(n)[::-1]
    edges = np.concatenate(([-0.2], seams, [0.2]))
    terrain = Terrain(
        pieces=tuple(
            GroundPiece(f"p{k}", float(a), float(b), 0.0, 0.01)
            for k, (a, b) in enumerate(zip(edges[:-1], edges[1:]))
        )
    )
    world = make_world(robot, terrain)
    pose = JointCoordinates(
        root=np.array([0.0, 9e-3 + robot.foot_radius, 0.0]),
        pitch=np.zeros(n - 1),
        hip=np.zeros(n),
        leg=np.full(n, 9e-3),
    )
    world.set_pose(pose)
    world.advance(round(0.5 / world.engine_cfg.physics_dt))
    per_foot, normal = contact_forces(world)
    sensed = world.contacts(world.pose()).foot
    assert sum(len(c) == 2 for c in per_foot) >= 4, "the feet should stand on seams"
    np.testing.assert_allclose(sensed, normal, rtol=1e-12, atol=1e-12)
    assert sensed.sum() == pytest.approx(total_mass(robot) * SimConfig().gravity, rel=1e-3)


@pytest.mark.parametrize("tree_root", ["head", "middle"])
def test_robot_stays_in_the_plane_and_the_kinematics_match_the_engine(tree_root):
    """Over 0.5 s of walking, the head-rooted joint coordinates the adapter reports give,
    through the numpy kinematics, MuJoCo's own site positions (to 1e-12 m: a wrong sign
    of a front pitch joint or a wrong root of a middle-rooted tree, `root_segment`,
    would be off by the leg's millimetres); the head's velocity equals MuJoCo's own
    velocity of T_1 and of the head segment (`mj_objectVelocity`; the head moves at
    ≥ 1 mm/s; to 1e-12 m/s and 1e-9 rad/s); and every body has y = 0 exactly."""
    cfg = compose_config(
        "engine=mujoco", "robot.n_legs=8", "seed=3", f"engine.tree_root={tree_root}"
    )
    terrain = build_terrain(cfg.terrain)
    init = random_initial_state(
        cfg.robot,
        cfg.controller,
        terrain,
        np.random.default_rng(cfg.seed),
        cfg.sim.initial_clearance,
    )
    world = MujocoWorld(cfg.robot, cfg.sim, cfg.engine, terrain)
    world.set_pose(init.pose, init.pose.hip, init.natural_length)
    assert world._r == root_segment(8, tree_root) == {"head": 1, "middle": 4}[tree_root]
    np.testing.assert_allclose(world.joint_state()[0].pitch, init.pose.pitch, atol=1e-15)
    world.command(np.full(8, 5.0), init.natural_length)
    m, d = world.model, world.data
    site = lambda name: d.site_xpos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, name)]  # noqa: E731
    head_site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "T_1")
    head_body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "seg_1")
    moved = 0.0
    for _ in range(50):
        world.advance(round(cfg.sim.control_dt / cfg.engine.physics_dt))
        q, qd = world.joint_state()
        pose = world.pose()
        mujoco.mj_forward(m, d)  # MuJoCo's positions and velocities of the current state
        assert np.all(d.xpos[:, 1] == 0.0)
        for i in range(8):
            np.testing.assert_allclose(site(f"C_{i + 1}")[[0, 2]], pose.r_c[i], atol=1e-12)
            np.testing.assert_allclose(site(f"L_{i + 1}")[[0, 2]], pose.r_l[i], atol=1e-12)
            np.testing.assert_allclose(site(f"T_{i + 1}")[[0, 2]], pose.r_t[i], atol=1e-12)
        v = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, head_site, v, 0)
        np.testing.assert_allclose(qd.root[:2], v[[3, 5]], atol=1e-12)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, head_body, v, 0)
        assert qd.root[2] == pytest.approx(v[1], abs=1e-9)
        moved = max(moved, float(np.abs(qd.root[:2]).max()))
    assert moved > 1e-3, "the head should move (m/s), or the velocity check says nothing"


def test_a_step_that_would_explode_is_refused():
    """MuJoCo's stiffness is explicit: at 1 ms the pitch chain's fastest mode
    (ω ≈ 5500 rad/s) is amplified every step, and the world says so before running."""
    world = make_world(physics_dt=1e-3, contact_timeconst=2e-3)
    world.set_pose(
        JointCoordinates(
            root=np.array([0.0, 9.3e-3, 0.0]),
            pitch=np.zeros(19),
            hip=np.zeros(20),
            leg=np.full(20, 9e-3),
        )
    )
    with pytest.raises(UnstableStepError, match="engine.physics_dt = 0.001"):
        world.check_step_stable()
    stable = make_world()
    stable.set_pose(
        JointCoordinates(
            root=np.array([0.0, 9.3e-3, 0.0]),
            pitch=np.zeros(19),
            hip=np.zeros(20),
            leg=np.full(20, 9e-3),
        )
    )
    assert stable.check_step_stable() <= 1.0 + 1e-6


def test_engine_warning_ends_the_run_as_diverged(tmp_path, monkeypatch, caplog):
    """MuJoCo silently resets a state whose acceleration is not finite (it only counts a
    warning); the run must stop and say so, not walk on from the reset pose. The warning
    goes to the log, not to a ``MUJOCO_LOG.TXT`` in the user's working directory."""
    monkeypatch.chdir(tmp_path)
    original = MujocoWorld.advance

    def poisoned(self, steps):
        if self.data.time > 0.3:
            self.data.qvel[0] = np.nan
        original(self, steps)

    monkeypatch.setattr(MujocoWorld, "advance", poisoned)
    summary = run(compose_config("engine=mujoco", "robot.n_legs=6", "sim.duration=1"), tmp_path)
    assert summary["status"] == "diverged"
    assert "MuJoCo warning mjWARN_BADQVEL" in summary["reason"]
    assert 0.1 <= summary["t_stop"] <= 0.12  # 0.3 s of engine time: 0.2 s settling
    assert any("MuJoCo: Nan, Inf or huge value in QVEL" in r.message for r in caplog.records)
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


def test_same_seed_same_bits_across_processes(tmp_path):
    from conftest import run_cli

    for name in ("a", "b"):
        res = run_cli(
            "engine=mujoco",
            "robot.n_legs=8",
            "sim.duration=1",
            "seed=5",
            f"hydra.run.dir={tmp_path / name}",
        )
        assert res.returncode == 0, res.stderr
    for table in ("legs.parquet", "body.parquet", "events.parquet"):
        assert (tmp_path / "a" / table).read_bytes() == (tmp_path / "b" / table).read_bytes()


def test_middle_rooted_tree_integrates_the_same_dynamics_as_a_head_rooted_one():
    """MuJoCo's tree can be rooted at the middle segment for speed (`root_segment`). The
    mechanism is the same whatever the root, but a first-order integrator steps
    positions linearly in its own coordinates, so two trees take different discrete
    steps of the same equations of motion: their difference must shrink with the step,
    in proportion to it. In the air (the robot 5 mm up, legs commanded as if walking,
    20 ms, no contact to make the motion discontinuous) the joint coordinates differ by
    6.6e-8 at 0.25 ms and 1.6e-8 at a quarter of it (ratio 0.246; first order: 0.25).
    A wrong sign, mass or spring constant on either side of the root would leave a
    difference that does not shrink with the step.

    (With contacts no such comparison holds: a 1e-12 m nudge of one tree's height moves
    its feet by 8e-7 m within 1 ms of landing, as much as changing the tree does;
    contact forces are checked by the statics and sensing tests above.)"""
    cfg = compose_config("engine=mujoco", "robot.n_legs=8", "seed=3")
    terrain = build_terrain(cfg.terrain)
    init = random_initial_state(
        cfg.robot, cfg.controller, terrain, np.random.default_rng(cfg.seed), 0.0
    )
    lifted = replace(init.pose, root=init.pose.root + [0.0, 5e-3, 0.0])
    difference = {}
    for dt in (2.5e-4, 6.25e-5):
        worlds = []
        for root in ("middle", "head"):
            engine = replace(cfg.engine, physics_dt=dt, tree_root=root)
            world = MujocoWorld(cfg.robot, cfg.sim, engine, terrain)
            world.set_pose(lifted, init.pose.hip, init.natural_length)
            world.command(np.where(init.phase == 0, 5.0, -5.0), init.natural_length)
            world.advance(round(20e-3 / dt))
            assert world.data.ncon == 0, "the robot must still be in the air"
            worlds.append(world)
        assert (worlds[0]._r, worlds[1]._r) == (4, 1)
        (q_mid, _), (q_head, _) = (w.joint_state() for w in worlds)
        difference[dt] = max(
            float(np.abs(getattr(q_mid, role) - getattr(q_head, role)).max())
            for role in ("root", "pitch", "hip", "leg")
        )
    assert 0.0 < difference[2.5e-4] < 1e-7
    assert difference[6.25e-5] / difference[2.5e-4] == pytest.approx(0.25, abs=0.05)
