"""The MuJoCo adapter: the only code of the framework that imports `mujoco`.

The robot of `centipede.engine.robot_model` is built with `mujoco.MjSpec` (no XML
templating) in SI units, and every spring of the model is a native MuJoCo element, so
a whole control step runs in C (`mj_step(m, d, nstep)`):

- pitch spring–damper at each inner T: the hinge's joint ``stiffness`` (spring
  reference 0) and ``damping``;
- rotational RTS at each leg base: an ``intvelocity`` actuator, force
  kp·(act − θ) with kp = ``robot.hip_stiffness``; its activation ``act`` is the
  natural angle θ̄, integrated by the engine from the commanded angular velocity (ctrl)
  at every physics step and clamped to ±``robot.hip_angle_limit`` (``actrange``) —
  exactly `centipede.actuators.LegActuators`; the damper is the hinge's ``damping``;
- linear RTS of each leg: a ``position`` actuator, force kp·(ctrl − l) with
  kp = ``robot.leg_stiffness`` and ctrl the commanded natural length; the damper is the
  slide's ``damping``.

Joint damping is integrated implicitly by every MuJoCo integrator; stiffness is always
explicit, so the step is bounded by the stiffest spring mode (checked when the world is
built, `check_step_stable`).

Engine traps at millimetre scale, and what is done about each:

- units: MuJoCo has no length-scale tolerances of the kind Bullet has (collision is
  analytic for spheres against boxes, ``margin`` is 0 here, ``mjMINVAL`` = 1e-15 is far
  below the smallest inertia, ≈ 7e-13 kg·m² of a foot), so the model runs in SI and no
  conversion is needed;
- soft contacts: the default time constant of 20 ms would let a foot sink ≈ 3.5 mm under
  its load (a ≈ g·(d·τ)² penetration), more than the foot itself; ``solref`` and
  ``solimp`` come from `MujocoConfig` with their reasons;
- self-collision: MuJoCo collides every pair of geoms of different bodies except parent
  and child; the robot's geoms get contype 2 / conaffinity 1 and the ground's
  contype 1 / conaffinity 2, so robot–robot and ground–ground pairs never collide;
- friction: MuJoCo combines two geoms' coefficients by their maximum; the ground carries
  0, so a contact has the robot geom's coefficient (as in the PyBullet adapter, whose
  ground carries 1 under a product rule). ``condim`` 3: sliding friction only (no
  torsional or rolling friction, which a point foot does not have);
- pieces with their own friction or compliance (`GroundPiece.own_contact`): neither the
  max rule nor solref mixing can give a foot and a body point different coefficients on
  one piece, so such a piece leaves the dynamic collision mechanism (contype 0) and gets
  one explicit contact pair per robot geom, with the exact coefficient of the product
  rule (`pair_friction`) and, if soft, a stiffness and damping (`soft_solref`);
- soft contacts are mass-normalised: MuJoCo's direct solref (−k, −b) is an acceleration
  per penetration, and a static load F sinks by (1 − d)·Â·F / k, with d the impedance
  (solimp's dmin = dmax) and Â the contact's inverse-mass approximation
  (``body_invweight0`` of the robot body, known only after compiling). The pair's
  solref is therefore set on the compiled model, k = K·(1 − d)·Â for a stiffness K
  (N/m), b = C·(1 − d)·Â for a damping C (N·s/m), so that F sinks by F / K;
- gravity: tilted by the terrain's slope (`Terrain.gravity`), the world is the slope
  frame;
- silent resets: MuJoCo resets the state when an acceleration becomes non-finite and
  only counts a warning; `engine_warning` reports every such count as a divergence;
- a log file in the user's directory: MuJoCo's default warning handler appends each
  warning to ``MUJOCO_LOG.TXT`` in the working directory (one appeared in this
  repository); the handler is replaced by one that logs through Python's `logging`
  (`_log_mujoco_warning`), and the run reports the warning itself as its divergence;
- sensing: the normal force on each foot and body point is a ``touch`` sensor on a site
  around it (the sum of the normal forces of the contacts inside the site), computed in
  C; the deepest penetration is the most negative ``d.contact.dist``;
- a serial chain is the worst case of MuJoCo's joint-space mass matrix (a joint's row
  couples it to every joint up to the root, so the fill grows as N²). With
  ``engine.tree_root = "middle"`` the tree is rooted at the middle segment
  (`root_segment`), halving the branches; the joints are still reported in the
  head-rooted coordinates of `JointCoordinates` (the pitch joints in front of the root
  turn the other way, and the root becomes the head's T_1). The two trees are the same
  mechanism, but a first-order step is linear in its own coordinates, so they take
  different discrete steps of the same equations: the difference is of the order of the
  integration error and shrinks with the step (tested). That is still enough to change
  which seeds cross a marginal obstacle, so the validated default stays "head".
"""

from __future__ import annotations

import logging

import mujoco
import numpy as np

from centipede.config import MujocoConfig, RobotConfig, SimConfig, as_dict
from centipede.engine.interface import ContactReading, DeepestContact, UnstableStepError
from centipede.engine.robot_model import (
    GROUND_HALF_WIDTH,
    foot_point,
    inertial,
    pitch_constants,
    segment_length,
    segment_points,
)
from centipede.kinematics import BodyPose, JointCoordinates, forward_kinematics
from centipede.springs import implicit_damping_spectral_radius
from terrains.model import GroundPiece, Terrain

#: Touch sites are this many times the radius of the sphere they enclose: a contact
#: point lies inside its sphere (half-way through the penetration), and sites of
#: neighbouring points (2 mm apart, radii ≤ 0.5 mm) never overlap.
_SITE_SCALE = 1.5
#: Collision bits: the robot collides with the ground only.
_ROBOT_CONTYPE, _ROBOT_CONAFFINITY = 2, 1
_GROUND_CONTYPE, _GROUND_CONAFFINITY = 1, 2

_log = logging.getLogger(__name__)


def _log_mujoco_warning(message: str) -> None:
    """MuJoCo's warning handler (process-wide): a log record, not ``MUJOCO_LOG.TXT``."""
    _log.warning("MuJoCo: %s", message)


_INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}
_SOLVERS = {
    "newton": mujoco.mjtSolver.mjSOL_NEWTON,
    "cg": mujoco.mjtSolver.mjSOL_CG,
    "pgs": mujoco.mjtSolver.mjSOL_PGS,
}
_CONES = {"pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL, "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC}
_JACOBIANS = {
    "dense": mujoco.mjtJacobian.mjJAC_DENSE,
    "sparse": mujoco.mjtJacobian.mjJAC_SPARSE,
    "auto": mujoco.mjtJacobian.mjJAC_AUTO,
}
_WARNINGS = {
    int(w): name for name, w in mujoco.mjtWarning.__members__.items() if name != "mjNWARNING"
}
assert sorted(_WARNINGS) == list(range(len(_WARNINGS)))


def contact_solref(engine: MujocoConfig) -> list[float]:
    """MuJoCo's ``solref`` of every contact: (time constant s, damping ratio)."""
    return [engine.contact_timeconst, engine.contact_dampratio]


def contact_solimp(engine: MujocoConfig) -> list[float]:
    """MuJoCo's ``solimp`` of every contact: (dmin, dmax, width m, midpoint, power);
    the last two are MuJoCo's defaults."""
    return [engine.contact_dmin, engine.contact_dmax, engine.contact_width, 0.5, 2.0]


def pair_friction(robot: RobotConfig, piece: GroundPiece, foot: bool) -> float:
    """Coefficient of a robot geom (a foot, else a body point) on ``piece``: the robot's
    own, scaled by the piece's material (``friction / robot.foot_friction``) — the
    product rule of the PyBullet adapter, exactly."""
    own = robot.foot_friction if foot else robot.body_friction
    if piece.friction is None:
        return own
    return own * piece.friction / robot.foot_friction


def soft_solref(piece: GroundPiece, engine: MujocoConfig, inverse_mass: float) -> list[float]:
    """MuJoCo's direct solref (−k, −b) that makes a contact on ``piece`` a spring of
    ``piece.stiffness`` (N/m) and a damper of ``piece.damping`` (N·s/m), for a contact of
    inverse-mass approximation ``inverse_mass`` (1/kg) and the impedance
    ``engine.contact_dmax`` (`soft_solimp`)."""
    assert piece.stiffness is not None and piece.damping is not None
    scale = (1.0 - engine.contact_dmax) * inverse_mass
    return [-piece.stiffness * scale, -piece.damping * scale]


def soft_solimp(engine: MujocoConfig) -> list[float]:
    """solimp of a soft contact: a constant impedance (dmin = dmax), so the spring is
    linear in the penetration."""
    return [engine.contact_dmax, engine.contact_dmax, engine.contact_width, 0.5, 2.0]


def root_segment(n_legs: int, tree_root: str) -> int:
    """The segment (1-based) MuJoCo's kinematic tree is rooted at (``engine.tree_root``).

    Same mechanism, shorter branches: MuJoCo's joint-space mass matrix is dense along
    each branch (a joint's row couples it to every joint between it and the root), and
    its factorisation and the Newton solver's Hessian cost grow with that fill. Rooted at
    the head, a 20-leg chain fills 813 entries; rooted in the middle, 543 — the step of a
    robot standing on all its feet falls from 76 to 57 µs at 20 legs and from 291 to
    233 µs at 41 (2026-12-16, one process, `benchmarks/README.md`)."""
    return 1 if tree_root == "head" else (n_legs + 1) // 2


def robot_geoms(robot: RobotConfig) -> list[tuple[str, bool]]:
    """(name, is a foot) of every collision geom of the robot."""
    geoms = [(p.name, False) for i in range(1, robot.n_legs + 1) for p in segment_points(robot, i)]
    return geoms + [(foot_point(robot, i).name, True) for i in range(1, robot.n_legs + 1)]


def build_spec(
    robot: RobotConfig, sim: SimConfig, engine: MujocoConfig, terrain: Terrain
) -> mujoco.MjSpec:
    """The world as an MjSpec: options, ground boxes, the robot, its actuators and
    touch sensors, SI; explicit contact pairs for the pieces with contact properties of
    their own (their soft solref is set after compiling, `MujocoWorld`)."""
    spec = mujoco.MjSpec()
    spec.modelname = "centipede"
    opt = spec.option
    opt.timestep = engine.physics_dt
    gx, gz = terrain.gravity(sim.gravity)
    opt.gravity = [gx, 0.0, gz]
    opt.integrator = _INTEGRATORS[engine.integrator]
    opt.solver = _SOLVERS[engine.solver]
    opt.cone = _CONES[engine.cone]
    opt.jacobian = _JACOBIANS[engine.jacobian]
    opt.iterations = engine.iterations
    opt.ls_iterations = engine.ls_iterations
    opt.tolerance = engine.tolerance
    opt.impratio = engine.impratio
    solref, solimp = contact_solref(engine), contact_solimp(engine)

    for piece in terrain.pieces:
        dynamic = piece.present and not piece.own_contact
        spec.worldbody.add_geom(
            name=f"ground:{piece.name}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.5 * piece.length, GROUND_HALF_WIDTH, 0.5 * piece.thickness],
            pos=[0.5 * (piece.x_start + piece.x_end), 0.0, piece.top - 0.5 * piece.thickness],
            contype=_GROUND_CONTYPE if dynamic else 0,
            conaffinity=_GROUND_CONAFFINITY if dynamic else 0,
            friction=[0.0, 0.0, 0.0],
            condim=3,
            solref=solref,
            solimp=solimp,
            margin=0.0,
        )

    def add_points(body: mujoco.MjsBody, points: list, friction: float) -> None:
        m = inertial(points)
        body.explicitinertial = True
        body.mass = m.mass
        body.ipos = [m.x, 0.0, m.z]
        body.inertia = [m.ixx, m.iyy, m.izz]
        for p in points:
            body.add_geom(
                name=p.name,
                type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[p.radius, 0.0, 0.0],
                pos=[p.x, 0.0, p.z],
                contype=_ROBOT_CONTYPE,
                conaffinity=_ROBOT_CONAFFINITY,
                friction=[friction, 0.0, 0.0],
                condim=3,
                solref=solref,
                solimp=solimp,
                margin=0.0,
                mass=0.0,
            )
            body.add_site(
                name=p.name,
                type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[_SITE_SCALE * p.radius, 0.0, 0.0],
                pos=[p.x, 0.0, p.z],
            )
            spec.add_sensor(
                name=p.name,
                type=mujoco.mjtSensor.mjSENS_TOUCH,
                objtype=mujoco.mjtObj.mjOBJ_SITE,
                objname=p.name,
            )

    slide, hinge = mujoco.mjtJoint.mjJNT_SLIDE, mujoco.mjtJoint.mjJNT_HINGE
    seg = segment_length(robot)
    pitch_k, pitch_c = pitch_constants(robot)
    r = root_segment(robot.n_legs, engine.tree_root)
    bodies: dict[int, mujoco.MjsBody] = {}
    # the root segment, then the segments in front of it (each the parent of the one
    # ahead), then those behind; segment i's frame is at T_i either way
    for i in [r, *range(r - 1, 0, -1), *range(r + 1, robot.n_legs + 1)]:
        if i == r:
            body = spec.worldbody.add_body(name=f"seg_{i}")
            body.add_joint(name="root_x", type=slide, axis=[1, 0, 0])
            body.add_joint(name="root_z", type=slide, axis=[0, 0, 1])
            body.add_joint(name="root_pitch", type=hinge, axis=[0, 1, 0])
        else:
            # the pitch spring at T_j joins segments j − 1 and j: behind the root it
            # turns segment j (its frame at T_j), in front of it segment j − 1 (the
            # joint at T_j, one segment length behind that segment's own T)
            j = i if i > r else i + 1
            body = bodies[i - 1 if i > r else i + 1].add_body(
                name=f"seg_{i}", pos=[-seg if i > r else seg, 0.0, 0.0]
            )
            body.add_joint(
                name=f"pitch_{j}",
                type=hinge,
                axis=[0, 1, 0],
                pos=[0.0 if i > r else -seg, 0.0, 0.0],
                stiffness=[float(pitch_k[j - 2]), 0.0, 0.0],
                springref=0.0,
                damping=[float(pitch_c[j - 2]), 0.0, 0.0],
            )
        bodies[i] = body
        add_points(body, segment_points(robot, i), robot.body_friction)
        foot = body.add_body(name=f"foot_{i}", pos=[-robot.t_to_c, 0.0, 0.0])
        foot.add_joint(
            name=f"hip_{i}", type=hinge, axis=[0, 1, 0], damping=[robot.hip_damping, 0.0, 0.0]
        )
        foot.add_joint(
            name=f"leg_{i}", type=slide, axis=[0, 0, -1], damping=[robot.leg_damping, 0.0, 0.0]
        )
        # the foot sphere sits at the body origin; the slide moves the body along the
        # leg, so its qpos is the leg length itself (as in the URDF)
        add_points(foot, [foot_point(robot, i)], robot.foot_friction)

    for i in range(1, robot.n_legs + 1):
        hip = spec.add_actuator(
            name=f"hip_{i}", target=f"hip_{i}", trntype=mujoco.mjtTrn.mjTRN_JOINT
        )
        hip.set_to_intvelocity(kp=robot.hip_stiffness, kv=0.0)
        hip.actlimited = True
        hip.actrange = [-robot.hip_angle_limit, robot.hip_angle_limit]
    for i in range(1, robot.n_legs + 1):
        leg = spec.add_actuator(
            name=f"leg_{i}", target=f"leg_{i}", trntype=mujoco.mjtTrn.mjTRN_JOINT
        )
        leg.set_to_position(kp=robot.leg_stiffness, kv=0.0)

    for piece in terrain.pieces:
        if not piece.own_contact:
            continue
        soft = piece.stiffness is not None
        for geom, foot in robot_geoms(robot):
            mu = pair_friction(robot, piece, foot)
            spec.add_pair(
                name=f"pair:{piece.name}:{geom}",
                geomname1=f"ground:{piece.name}",
                geomname2=geom,
                condim=3,
                friction=[mu, mu, 0.0, 0.0, 0.0],
                solref=solref,  # soft: replaced after compiling (`soft_solref`)
                solimp=soft_solimp(engine) if soft else solimp,
                margin=0.0,
            )
    return spec


class MujocoWorld:
    """One simulated world in its own MjModel/MjData."""

    name = "mujoco"

    def __init__(
        self, robot: RobotConfig, sim: SimConfig, engine: MujocoConfig, terrain: Terrain
    ) -> None:
        self.robot, self.sim, self.engine_cfg = robot, sim, engine
        self.n_legs = n = robot.n_legs
        mujoco.set_mju_user_warning(_log_mujoco_warning)
        self.spec = build_spec(robot, sim, engine, terrain)
        self.model = self.spec.compile()
        m = self.model
        self._set_soft_pairs(terrain)
        self.data = mujoco.MjData(m)
        self._pieces = {p.name: p for p in terrain.pieces}
        self._ground = {
            p.name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"ground:{p.name}")
            for p in terrain.pieces
        }
        qadr = m.jnt_qposadr
        jid = lambda name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)  # noqa: E731
        # a planar chain has one DOF per joint: qpos and qvel share their addresses
        assert m.nq == m.nv == 3 * n + 2
        self._root = np.array([qadr[jid(k)] for k in ("root_x", "root_z", "root_pitch")])
        self._pitch = np.array([qadr[jid(f"pitch_{i}")] for i in range(2, n + 1)], dtype=int)
        self._hip = np.array([qadr[jid(f"hip_{i}")] for i in range(1, n + 1)])
        self._leg = np.array([qadr[jid(f"leg_{i}")] for i in range(1, n + 1)])
        #: The tree is rooted at segment r (`root_segment`): the pitch joints at T_2 … T_r
        #: turn the segment in front of them, so their angle is minus the pitch of
        #: `JointCoordinates` (segment j relative to segment j − 1).
        self._r = r = root_segment(n, engine.tree_root)
        self._pitch_sign = np.where(np.arange(2, n + 1) <= r, -1.0, 1.0)
        self._head_site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "T_1")
        self._seg = segment_length(robot)
        sensor = {
            mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_SENSOR, s): m.sensor_adr[s]
            for s in range(m.nsensor)
        }
        self._foot_sensors = np.array([sensor[f"L_{i}"] for i in range(1, n + 1)])
        body_names = [f"{k}_{i}" for i in range(1, n + 1) for k in ("T", "C")]
        body_names.append(f"T_{n + 1}")
        self._body_sensors = np.array([sensor[b] for b in body_names])
        #: MuJoCo's warning counters (a live view) and their values at the last check
        self._warning_counts = self.data.warning.number
        self._warnings_seen = self._warning_counts.copy()
        self._joints: tuple[JointCoordinates, JointCoordinates] | None = None
        self._pose: BodyPose | None = None

    def _set_soft_pairs(self, terrain: Terrain) -> None:
        """The solref of every soft pair, from its robot body's inverse weight (known
        only now that the model is compiled; `soft_solref`)."""
        m = self.model
        for piece in terrain.pieces:
            if piece.stiffness is None:
                continue
            for geom, _ in robot_geoms(self.robot):
                p = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_PAIR, f"pair:{piece.name}:{geom}")
                body = m.geom_bodyid[m.pair_geom2[p]]
                m.pair_solref[p] = soft_solref(piece, self.engine_cfg, m.body_invweight0[body, 0])

    # -- state -----------------------------------------------------------------------------
    def set_pose(
        self,
        q: JointCoordinates,
        natural_angle: np.ndarray | None = None,
        natural_length: np.ndarray | None = None,
    ) -> None:
        """Place the robot at joint positions q (SI), at rest, with the RTS natural
        angles (rad) and lengths (m) (default: the pose's own)."""
        natural_angle = q.hip if natural_angle is None else natural_angle
        natural_length = q.leg if natural_length is None else natural_length
        d = self.data
        mujoco.mj_resetData(self.model, d)
        # the root is segment r's T and pitch; the joints in front of it turn the other way
        pose = forward_kinematics(self.robot, q)
        r = self._r
        d.qpos[self._root] = [pose.r_t[r - 1, 0], pose.r_t[r - 1, 1], pose.psi[r - 1]]
        d.qpos[self._pitch] = self._pitch_sign * q.pitch
        d.qpos[self._hip] = q.hip
        d.qpos[self._leg] = q.leg
        d.qvel[:] = 0.0
        self.command(np.zeros(self.n_legs), natural_length, natural_angle)
        mujoco.mj_forward(self.model, d)
        self._joints = self._pose = None

    def command(
        self,
        angular_velocity: np.ndarray,
        natural_length: np.ndarray,
        natural_angle: np.ndarray | None = None,
    ) -> None:
        n, d = self.n_legs, self.data
        d.ctrl[:n] = angular_velocity
        d.ctrl[n:] = natural_length
        if natural_angle is not None:
            lim = self.robot.hip_angle_limit
            d.act[:] = np.clip(natural_angle, -lim, lim)

    def advance(self, steps: int) -> None:
        if steps > 0:
            mujoco.mj_step(self.model, self.data, nstep=steps)
        self._joints = self._pose = None

    def natural_angle(self) -> np.ndarray:
        return self.data.act.copy()

    def joint_state(self) -> tuple[JointCoordinates, JointCoordinates]:
        """Joint positions and velocities in the head-rooted coordinates of
        `JointCoordinates`. Rooted at the head, MuJoCo's own coordinates are those;
        rooted further back (`root_segment`) the pitch joints in front of the root
        change sign, and the root becomes the head's T_1 and pitch — its position from
        MuJoCo's own site, its velocity by the chain rule along the segments in front."""
        if self._joints is None:
            self._joints = self._head_rooted()
        return self._joints

    def pose(self) -> BodyPose:
        if self._pose is None:
            self._pose = forward_kinematics(self.robot, self.joint_state()[0])
        return self._pose

    def _head_rooted(self) -> tuple[JointCoordinates, JointCoordinates]:
        d, n, r = self.data, self.n_legs, self._r
        # fancy indexing copies: nothing returned is a view of the engine's live buffers
        qpos, qvel = d.qpos, d.qvel
        pitch, pitch_v = qpos[self._pitch], qvel[self._pitch]
        root, root_v = qpos[self._root], qvel[self._root]
        if r > 1:
            pitch *= self._pitch_sign
            pitch_v *= self._pitch_sign
            mujoco.mj_kinematics(self.model, d)
            # ψ_i = ψ_r + Σ_{j=r+1..i} pitch_j − Σ_{j=i+1..r} pitch_j, and its rate alike
            psi, psi_v = np.zeros(n), np.zeros(n)
            np.cumsum(pitch, out=psi[1:])
            np.cumsum(pitch_v, out=psi_v[1:])
            psi += root[2] - psi[r - 1]
            psi_v += root_v[2] - psi_v[r - 1]
            # T_1 = T_r + Σ_{i<r} seg·(cos ψ_i, −sin ψ_i), and its velocity term by term
            front, w = psi[: r - 1], self._seg * psi_v[: r - 1]
            head = d.site_xpos[self._head_site]
            root = np.array([head[0], head[2], psi[0]])
            root_v = np.array(
                [
                    root_v[0] - float(np.dot(w, np.sin(front))),
                    root_v[1] - float(np.dot(w, np.cos(front))),
                    psi_v[0],
                ]
            )
        hip, leg = self._hip, self._leg
        return (
            JointCoordinates(root=root, pitch=pitch, hip=qpos[hip], leg=qpos[leg]),
            JointCoordinates(root=root_v, pitch=pitch_v, hip=qvel[hip], leg=qvel[leg]),
        )

    def contacts(self, pose: BodyPose) -> ContactReading:
        d = self.data
        sensed = d.sensordata
        dist = d.contact.dist[: d.ncon]
        deepest = float(-min(0.0, dist.min())) if dist.size else 0.0
        return ContactReading(
            foot=sensed[self._foot_sensors],
            body=sensed[self._body_sensors],
            max_penetration=deepest,
        )

    def deepest_contact(self) -> DeepestContact | None:
        d, m = self.data, self.model
        pieces = {g: name for name, g in self._ground.items()}
        pair = np.stack((d.contact.geom1[: d.ncon], d.contact.geom2[: d.ncon]), axis=1)
        grounded = np.flatnonzero(np.isin(pair, list(pieces)).any(axis=1))
        if not grounded.size:
            return None
        k = int(grounded[np.argmin(d.contact.dist[grounded])])
        g1, g2 = (int(g) for g in pair[k])
        ground, robot = (g1, g2) if g1 in pieces else (g2, g1)
        x, _, z = d.contact.pos[k]
        return DeepestContact(
            point=mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, robot),
            piece=pieces[ground],
            x=float(x),
            z=float(z),
            depth=max(0.0, -float(d.contact.dist[k])),
        )

    def engine_warning(self) -> str | None:
        """MuJoCo's own warnings since the last call (bad accelerations, positions or
        velocities — after which it has reset the state —, a full contact arena, a
        singular inertia), as a sentence; None when it raised none."""
        counts = self._warning_counts
        # the counters are a strided view into MuJoCo's struct: its bytes compare in
        # 0.2 µs, an elementwise comparison takes ≈ 6 µs (every control step)
        if counts.tobytes() == self._warnings_seen.tobytes():
            return None
        new = np.flatnonzero(counts > self._warnings_seen)
        self._warnings_seen = counts.copy()
        first = int(new[0])
        return (
            f"MuJoCo warning {_WARNINGS[first]} (info {self.data.warning[first].lastinfo}):"
            f" the engine reset or clipped its state"
        )

    def lose_leg(self, leg: int) -> None:
        """Switch the collisions of foot ``leg`` (0-based) off for good: the lost leg's
        foot is inert (its body, joints, mass and touch sensor stay; the sensor reads 0)."""
        g = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, f"L_{leg + 1}")
        self.model.geom_contype[g] = 0
        self.model.geom_conaffinity[g] = 0

    # -- terrain -----------------------------------------------------------------------------
    def remove_piece(self, name: str) -> None:
        g = self._ground[name]
        self.model.geom_contype[g] = 0
        self.model.geom_conaffinity[g] = 0

    def restore_piece(self, name: str, top: float) -> None:
        piece, g = self._pieces[name], self._ground[name]
        self.model.geom_pos[g] = [
            0.5 * (piece.x_start + piece.x_end),
            0.0,
            top - 0.5 * piece.thickness,
        ]
        self.model.geom_contype[g] = _GROUND_CONTYPE
        self.model.geom_conaffinity[g] = _GROUND_CONAFFINITY
        mujoco.mj_forward(self.model, self.data)

    # -- checks and reports ----------------------------------------------------------------
    def stiffness_damping(self) -> tuple[np.ndarray, np.ndarray]:
        """Stiffness and damping of every joint's springs (nv,), SI: joint springs
        plus the actuators' proportional gains."""
        m = self.model
        k = m.jnt_stiffness[m.dof_jntid].copy()
        for a in range(m.nu):
            k[m.jnt_dofadr[m.actuator_trnid[a, 0]]] += m.actuator_gainprm[a, 0]
        return k, m.dof_damping.copy()

    def check_step_stable(self, tolerance: float = 1e-6) -> float:
        m, d = self.model, self.data
        mujoco.mj_forward(m, d)
        mass = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, mass)
        k, c = self.stiffness_damping()
        rho = implicit_damping_spectral_radius(mass, k, c, self.engine_cfg.physics_dt)
        if rho > 1.0 + tolerance:
            raise UnstableStepError(
                f"engine.physics_dt = {self.engine_cfg.physics_dt!r} s is too long for MuJoCo's "
                f"explicit joint stiffness: one step amplifies the fastest mode by "
                f"{rho:.3f} (> 1). Shorten engine.physics_dt, or lower robot.body_stiffness "
                f"(× robot.body_stiffness_profile) / robot.leg_stiffness / robot.hip_stiffness"
            )
        return rho

    def engine_parameters(self) -> dict:
        """The settings of `MujocoConfig`, MuJoCo's version, the contact parameters as
        MuJoCo takes them, and the compiled model's sizes."""
        e = self.engine_cfg
        return dict(
            as_dict(e),
            engine="mujoco",
            mujoco_version=mujoco.__version__,
            timestep=self.model.opt.timestep,
            solref=contact_solref(e),
            solimp=contact_solimp(e),
            nq=int(self.model.nq),
            nu=int(self.model.nu),
            ngeom=int(self.model.ngeom),
            gravity=self.model.opt.gravity.tolist(),
            npair=int(self.model.npair),
        )

    def close(self) -> None:
        """Nothing to release: the model and data are freed with the object."""

    def __enter__(self) -> MujocoWorld:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
