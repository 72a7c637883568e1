"""The PyBullet adapter: the only code of the framework that talks to the engine.

It owns one physics client in DIRECT mode (never the implicit default client), builds
the terrain and the robot, applies the spring–dampers every physics step, and reports
joint coordinates and contact forces in SI. Conversions to and from engine units go
through `centipede.units` only.

Engine traps at centimetre-to-millimetre scale, and what is done about each:

- collision margin / contact breaking threshold / "minimum object size ≈ 0.2 units":
  the engine runs in millimetres (see `centipede.units`), and the contact breaking
  threshold is set from the config (default 20 µm, well below the 0.3 mm foot);
- joint velocity clamp (100 units/s = 0.1 m/s here): raised to
  ``sim.max_linear_joint_velocity`` / ``sim.max_angular_joint_velocity``; reaching it is
  reported as a divergence by the simulation;
- default link damping (0.04 linear and angular): set to 0, the model's dampers are the
  only dissipation besides contact;
- motors: every joint's default velocity motor is disabled (force 0) before torques are
  applied, otherwise it would act as an extra damper;
- friction: combined friction is the product of both bodies' coefficients, so ground
  pieces have 1.0 and robot links carry the model's coefficient. PyBullet ignores
  ``lateralFriction`` when it comes in one ``changeDynamics`` call with
  ``maxJointVelocity`` or ``linearDamping`` (measured: the links kept Bullet's default
  0.5 whatever ``robot.foot_friction`` / ``robot.body_friction`` said), so it is set in
  a call of its own (`_configure_robot`; tests/test_ground.py reads it back and
  measures it at slip). A piece with its own ``friction`` carries
  friction / ``robot.foot_friction``, so a foot gets exactly the configured coefficient
  on it (a body point ``body_friction`` × the same factor); cone friction is off:
  the pyramid approximation is exact for motion confined to the x–z plane (the second
  friction direction is along y, where the robot has no degree of freedom) and it halves
  the cost of a contact step;
- soft pieces: ``contactStiffness`` / ``contactDamping`` on the piece. Bullet combines
  two bodies' stiffnesses in series (1/(1/k₁ + 1/k₂)) and their dampings as a sum; a
  robot link has no stiffness of its own (infinite: the piece's is the contact's) but a
  default damping of 0.1 engine units (1e-4 N·s/m), which is subtracted from the piece's
  so the sum is the configured damping (`soft_contact`);
- gravity: tilted by the terrain's slope (`Terrain.gravity`), the world is the slope
  frame;
- degrees of freedom: PyBullet's commands carry at most 128; `centipede.config`
  rejects larger robots before they reach the engine.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet

from centipede.actuators import LegActuators
from centipede.config import PybulletConfig, RobotConfig, SimConfig
from centipede.engine.interface import ContactReading, DeepestContact, UnstableStepError
from centipede.engine.robot_model import GROUND_HALF_WIDTH, pitch_constants
from centipede.engine.urdf import robot_urdf
from centipede.kinematics import BodyPose, JointCoordinates, forward_kinematics
from centipede.springs import explicit_spectral_radius, spring_damper_force
from centipede.units import ENGINE_UNITS
from terrains.model import GroundPiece, Terrain

#: Bullet's collision filter of static bodies: group StaticFilter, mask All ^ Static.
_STATIC_GROUP, _STATIC_MASK = 2, -1 ^ 2
#: Bullet's default contact damping of a collision object (engine units), added to a
#: soft piece's in a contact (btCollisionObject::m_contactDamping).
_LINK_CONTACT_DAMPING = 0.1


@dataclass(frozen=True)
class JointLayout:
    """Engine joint indices by role (all joints are single-DOF)."""

    root: np.ndarray  # (3,) root_x, root_z, root_pitch
    pitch: np.ndarray  # (n−1,)
    hip: np.ndarray  # (n,)
    leg: np.ndarray  # (n,)
    names: tuple[str, ...]

    @classmethod
    def from_names(cls, names: list[str], n_legs: int) -> JointLayout:
        index = {name: j for j, name in enumerate(names)}
        return cls(
            root=np.array([index["root_x"], index["root_z"], index["root_pitch"]]),
            pitch=np.array([index[f"pitch_{i}"] for i in range(2, n_legs + 1)], dtype=int),
            hip=np.array([index[f"hip_{i}"] for i in range(1, n_legs + 1)]),
            leg=np.array([index[f"leg_{i}"] for i in range(1, n_legs + 1)]),
            names=tuple(names),
        )


class PybulletWorld:
    """One simulated world: terrain pieces and the robot, in its own DIRECT client.

    Implements `centipede.engine.interface.Engine`; the spring–dampers are explicit
    forces applied from Python at every physics step (`step`), so `advance` loops in
    Python over the physics steps of a control step."""

    name = "pybullet"

    def __init__(
        self,
        robot: RobotConfig,
        sim: SimConfig,
        engine: PybulletConfig,
        terrain: Terrain,
        urdf_path: Path,
    ) -> None:
        self.robot = robot
        self.sim = sim
        self.engine_cfg = engine
        self.physics_dt = engine.physics_dt
        self.actuators = LegActuators(
            np.zeros(robot.n_legs), np.full(robot.n_legs, 0.0), robot.hip_angle_limit
        )
        self.units = ENGINE_UNITS
        self.n_legs = robot.n_legs
        # per engine state: the raw joint read, its SI coordinates, its pose
        self._state: tuple[np.ndarray, np.ndarray] | None = None
        self._joints: tuple[JointCoordinates, JointCoordinates] | None = None
        self._pose: BodyPose | None = None
        self.client = pybullet.connect(pybullet.DIRECT)
        if self.client < 0:
            raise RuntimeError("could not start a PyBullet DIRECT client")
        try:
            self._configure_engine(terrain)
            self.ground_ids = self._build_terrain(terrain)
            urdf_path.write_text(robot_urdf(robot, self.units))
            self.robot_id = pybullet.loadURDF(
                str(urdf_path),
                useFixedBase=True,
                flags=pybullet.URDF_USE_INERTIA_FROM_FILE,
                physicsClientId=self.client,
            )
            names = [
                pybullet.getJointInfo(self.robot_id, j, physicsClientId=self.client)[1].decode()
                for j in range(pybullet.getNumJoints(self.robot_id, physicsClientId=self.client))
            ]
            self.layout = JointLayout.from_names(names, self.n_legs)
            self._configure_robot()
            self._set_piece_friction(terrain)
        except Exception:
            self.close()
            raise

    # -- construction --------------------------------------------------------------------
    def _configure_engine(self, terrain: Terrain) -> None:
        u, e = self.units, self.engine_cfg
        gx, gz = terrain.gravity(self.sim.gravity)
        self._gravity = [gx, 0.0, gz]
        pybullet.setGravity(
            gx * u.acceleration, 0.0, gz * u.acceleration, physicsClientId=self.client
        )
        pybullet.setPhysicsEngineParameter(
            fixedTimeStep=e.physics_dt * u.time,
            numSubSteps=0,
            numSolverIterations=e.solver_iterations,
            contactBreakingThreshold=e.contact_breaking_threshold * u.length,
            enableConeFriction=0,
            deterministicOverlappingPairs=1,
            physicsClientId=self.client,
        )

    def _build_terrain(self, terrain: Terrain) -> dict[str, int]:
        """Create every piece now, absent ones with their collisions off."""
        u = self.units.length
        ids = {}
        for piece in terrain.pieces:
            half = [0.5 * piece.length * u, GROUND_HALF_WIDTH * u, 0.5 * piece.thickness * u]
            shape = pybullet.createCollisionShape(
                pybullet.GEOM_BOX, halfExtents=half, physicsClientId=self.client
            )
            centre = [
                0.5 * (piece.x_start + piece.x_end) * u,
                0.0,
                (piece.top - 0.5 * piece.thickness) * u,
            ]
            body = pybullet.createMultiBody(
                0.0, shape, basePosition=centre, physicsClientId=self.client
            )
            pybullet.changeDynamics(
                body, -1, lateralFriction=1.0, restitution=0.0, physicsClientId=self.client
            )
            if piece.stiffness is not None:
                stiffness, damping = self.soft_contact(piece)
                pybullet.changeDynamics(
                    body,
                    -1,
                    contactStiffness=stiffness,
                    contactDamping=damping,
                    physicsClientId=self.client,
                )
            ids[piece.name] = body
        self._pieces = {piece.name: piece for piece in terrain.pieces}
        for piece in terrain.pieces:
            if not piece.present:
                self._filter(ids[piece.name], False)
        return ids

    def _set_piece_friction(self, terrain: Terrain) -> None:
        """A piece with its own ``friction`` carries friction / ``robot.foot_friction``,
        so that Bullet's product makes the foot–piece coefficient exactly the configured
        one (and a body point's body_friction × the same factor)."""
        for piece in terrain.pieces:
            if piece.friction is not None:
                pybullet.changeDynamics(
                    self.ground_ids[piece.name],
                    -1,
                    lateralFriction=piece.friction / self.robot.foot_friction,
                    physicsClientId=self.client,
                )

    def soft_contact(self, piece: GroundPiece) -> tuple[float, float]:
        """(contactStiffness, contactDamping) of a soft piece, engine units, such that
        Bullet's combination with a robot link (stiffness in series with the link's
        infinite one, dampings summed with the link's default `_LINK_CONTACT_DAMPING`)
        is the piece's stiffness and damping."""
        assert piece.stiffness is not None and piece.damping is not None
        u = self.units
        return (
            piece.stiffness * u.linear_stiffness,
            piece.damping * u.linear_damping - _LINK_CONTACT_DAMPING,
        )

    def _filter(self, body: int, collide: bool) -> None:
        group, mask = (_STATIC_GROUP, _STATIC_MASK) if collide else (0, 0)
        pybullet.setCollisionFilterGroupMask(body, -1, group, mask, physicsClientId=self.client)

    def remove_piece(self, name: str) -> None:
        """Switch a ground piece's collisions off. The body stays in the engine, so ids
        and the engine's object order never change."""
        self._filter(self.ground_ids[name], False)

    def restore_piece(self, name: str, top: float) -> None:
        """Switch a piece's collisions back on (Bullet's own filter for static bodies:
        group StaticFilter = 2, mask AllFilter ^ StaticFilter), its top at ``top`` (m)."""
        piece, body, u = self._pieces[name], self.ground_ids[name], self.units.length
        centre = [0.5 * (piece.x_start + piece.x_end) * u, 0.0, (top - 0.5 * piece.thickness) * u]
        pybullet.resetBasePositionAndOrientation(
            body, centre, [0.0, 0.0, 0.0, 1.0], physicsClientId=self.client
        )
        self._filter(body, True)

    def lose_leg(self, leg: int) -> None:
        """Switch the collisions of foot ``leg`` (0-based) off for good: the lost leg's
        foot is inert (its link, joints and mass stay, so ids never change)."""
        pybullet.setCollisionFilterGroupMask(
            self.robot_id, int(self.layout.leg[leg]), 0, 0, physicsClientId=self.client
        )

    def _configure_robot(self) -> None:
        r, u, lay = self.robot, self.units, self.layout
        n_joints = len(lay.names)
        self._all = list(range(n_joints))
        pybullet.setJointMotorControlArray(
            self.robot_id,
            self._all,
            pybullet.VELOCITY_CONTROL,
            forces=[0.0] * n_joints,
            physicsClientId=self.client,
        )
        sliding = set(lay.root[:2].tolist()) | set(lay.leg.tolist())
        v_linear = self.sim.max_linear_joint_velocity * u.velocity
        v_angular = self.sim.max_angular_joint_velocity * u.angular_velocity
        foot_links = set(lay.leg.tolist())
        for link in range(-1, n_joints):
            friction = r.foot_friction if link in foot_links else r.body_friction
            v_max = v_linear if link in sliding else v_angular
            pybullet.changeDynamics(
                self.robot_id,
                link,
                linearDamping=0.0,
                angularDamping=0.0,
                jointDamping=0.0,
                maxJointVelocity=v_max,
                restitution=0.0,
                rollingFriction=0.0,
                spinningFriction=0.0,
                physicsClientId=self.client,
            )
            # a call of its own: given with maxJointVelocity or linearDamping,
            # lateralFriction is ignored (module docstring)
            pybullet.changeDynamics(
                self.robot_id, link, lateralFriction=friction, physicsClientId=self.client
            )
        # Spring constants in engine units, indexed by engine joint.
        self._stiffness = np.zeros(n_joints)
        self._damping = np.zeros(n_joints)
        pitch_k, pitch_c = pitch_constants(r)
        self._stiffness[lay.pitch] = pitch_k * u.angular_stiffness
        self._damping[lay.pitch] = pitch_c * u.angular_damping
        self._stiffness[lay.hip] = r.hip_stiffness * u.angular_stiffness
        self._damping[lay.hip] = r.hip_damping * u.angular_damping
        self._stiffness[lay.leg] = r.leg_stiffness * u.linear_stiffness
        self._damping[lay.leg] = r.leg_damping * u.linear_damping
        self._rest = np.zeros(n_joints)
        self._v_clamps = (v_linear, v_angular)
        # the URDF tree puts the joints in the order root x, z, pitch, then hip_i,
        # leg_i, pitch_i+1 per segment: strided slices then read them without copies
        n = self.n_legs
        strided = (
            np.array_equal(lay.root, [0, 1, 2])
            and np.array_equal(lay.hip, 3 + 3 * np.arange(n))
            and np.array_equal(lay.leg, 4 + 3 * np.arange(n))
            and np.array_equal(lay.pitch, 5 + 3 * np.arange(n - 1))
        )
        self._root: slice | np.ndarray
        self._pitch: slice | np.ndarray
        self._hip: slice | np.ndarray
        self._leg: slice | np.ndarray
        self._root, self._pitch, self._hip, self._leg = (
            (slice(0, 3), slice(5, 3 * n, 3), slice(3, 3 * n + 1, 3), slice(4, 3 * n + 2, 3))
            if strided
            else (lay.root, lay.pitch, lay.hip, lay.leg)
        )
        self._link_to_foot = {int(j): i for i, j in enumerate(lay.leg)}
        # seg_i link index = its pitch joint (root_pitch for seg_1)
        seg_links = [int(lay.root[2])] + [int(j) for j in lay.pitch]
        self._link_to_segment = {j: i for i, j in enumerate(seg_links)}

    # -- state -----------------------------------------------------------------------------
    def set_pose(
        self,
        q: JointCoordinates,
        natural_angle: np.ndarray | None = None,
        natural_length: np.ndarray | None = None,
    ) -> None:
        """Place the robot at joint positions q (SI), at rest, with the RTS natural
        angles (rad) and lengths (m) (default: the pose's own)."""
        values = self._to_engine_vector(q)
        for j in self._all:
            pybullet.resetJointState(
                self.robot_id, j, float(values[j]), 0.0, physicsClientId=self.client
            )
        self._state = self._joints = self._pose = None
        self.actuators = LegActuators(
            q.hip if natural_angle is None else natural_angle,
            q.leg if natural_length is None else natural_length,
            self.robot.hip_angle_limit,
        )

    def command(
        self,
        angular_velocity: np.ndarray,
        natural_length: np.ndarray,
        natural_angle: np.ndarray | None = None,
    ) -> None:
        """Take the controller's targets (see `Engine.command`)."""
        self.actuators.command(angular_velocity, natural_length, natural_angle)

    def advance(self, steps: int) -> None:
        """``steps`` physics steps with the current commands, the natural angles
        integrated after each (a Python loop: PyBullet's springs are Python forces)."""
        act, dt = self.actuators, self.physics_dt
        for _ in range(steps):
            self.step(act.natural_angle, act.natural_length)
            act.advance(dt)

    def natural_angle(self) -> np.ndarray:
        """The RTS natural angles now (n,), rad."""
        return self.actuators.natural_angle

    def deepest_contact(self) -> DeepestContact | None:
        pieces = {body: name for name, body in self.ground_ids.items()}
        points = [
            c
            for c in pybullet.getContactPoints(bodyA=self.robot_id, physicsClientId=self.client)
            if c[2] in pieces
        ]
        if not points:
            return None
        cp = min(points, key=lambda c: c[8])
        link, u = cp[3], self.units.length
        leg = self._link_to_foot.get(link)
        point = f"L_{leg + 1}" if leg is not None else f"segment {self._link_to_segment[link] + 1}"
        piece = pieces[cp[2]]
        return DeepestContact(
            point=point,
            piece=piece,
            x=cp[5][0] / u,
            z=cp[5][2] / u,
            depth=max(0.0, -cp[8] / u),
        )

    def engine_warning(self) -> str | None:
        """PyBullet reports no numerical failure of its own; the divergence checks of
        `centipede.divergence` (velocity clamps, penetration) catch its blow-ups."""
        return None

    def _to_engine_vector(self, q: JointCoordinates) -> np.ndarray:
        lay, u = self.layout, self.units
        out = np.zeros(len(lay.names))
        out[lay.root[:2]] = q.root[:2] * u.length
        out[lay.root[2]] = q.root[2]
        out[lay.pitch] = q.pitch
        out[lay.hip] = q.hip
        out[lay.leg] = q.leg * u.length
        return out

    def _from_engine_vector(self, values: np.ndarray, scale_length: float) -> JointCoordinates:
        root = values[self._root].astype(float)
        root[:2] /= scale_length
        return JointCoordinates(
            root=root,
            pitch=values[self._pitch],
            hip=values[self._hip],
            leg=values[self._leg] / scale_length,
        )

    def _read_joints(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions and velocities, engine order and units. Read once per engine
        state: the control step and the physics step after it share one read."""
        if self._state is None:
            states = pybullet.getJointStates(self.robot_id, self._all, physicsClientId=self.client)
            self._state = (
                np.fromiter((s[0] for s in states), float, len(states)),
                np.fromiter((s[1] for s in states), float, len(states)),
            )
        return self._state

    def joint_state(self) -> tuple[JointCoordinates, JointCoordinates]:
        """Joint positions and velocities, SI (m, rad; m/s, rad/s); computed once per
        engine state."""
        if self._joints is None:
            q, qd = self._read_joints()
            u = self.units.length
            self._joints = self._from_engine_vector(q, u), self._from_engine_vector(qd, u)
        return self._joints

    def pose(self) -> BodyPose:
        """World positions of the robot's points now (SI), by the planar kinematics of
        its joint coordinates; computed once per engine state (the sensing and the
        controller share it)."""
        if self._pose is None:
            self._pose = forward_kinematics(self.robot, self.joint_state()[0])
        return self._pose

    # -- stepping --------------------------------------------------------------------------
    def step(self, natural_angle: np.ndarray, natural_length: np.ndarray) -> None:
        """Apply every spring–damper with the given RTS rest positions (rad, m), then
        advance the engine by one physics step."""
        lay = self.layout
        rest = self._rest
        rest[lay.hip] = natural_angle
        rest[lay.leg] = natural_length * self.units.length
        q, qd = self._read_joints()
        force = spring_damper_force(q, qd, rest, self._stiffness, self._damping)
        pybullet.setJointMotorControlArray(
            self.robot_id,
            self._all,
            pybullet.TORQUE_CONTROL,
            forces=force.tolist(),
            physicsClientId=self.client,
        )
        pybullet.stepSimulation(physicsClientId=self.client)
        self._state = self._joints = self._pose = None

    def contacts(self, pose: BodyPose) -> ContactReading:
        """Normal forces of the robot's contacts with the ground after the last step.

        ``pose`` (the current world pose, SI) attributes each body contact to the
        nearest body point T_i or C_i of its segment.
        """
        u = self.units
        foot = np.zeros(self.n_legs)
        body = np.zeros(2 * self.n_legs + 1)
        deepest = 0.0
        points = None
        for cp in pybullet.getContactPoints(bodyA=self.robot_id, physicsClientId=self.client):
            link, distance, force = cp[3], cp[8], cp[9]
            deepest = min(deepest, distance)
            leg = self._link_to_foot.get(link)
            if leg is not None:
                foot[leg] += force
                continue
            seg = self._link_to_segment.get(link)
            if seg is None:
                continue
            if points is None:
                points = np.empty((2 * self.n_legs + 1, 2))
                points[0::2] = pose.r_t
                points[1::2] = pose.r_c
            candidates = np.arange(2 * seg, min(2 * seg + 3, 2 * self.n_legs + 1))
            where = np.array([cp[5][0], cp[5][2]]) / u.length
            nearest = candidates[np.argmin(np.linalg.norm(points[candidates] - where, axis=1))]
            body[nearest] += force
        return ContactReading(
            foot=foot / u.force, body=body / u.force, max_penetration=-deepest / u.length
        )

    # -- checks and reports ----------------------------------------------------------------
    def explicit_step_spectral_radius(self) -> float:
        """Spectral radius of one physics step of the springs at the current pose
        (≤ 1 is stable; see `centipede.springs`)."""
        q, _ = self._read_joints()
        mass = np.array(
            pybullet.calculateMassMatrix(self.robot_id, q.tolist(), physicsClientId=self.client)
        )
        return explicit_spectral_radius(
            mass, self._stiffness, self._damping, self.physics_dt * self.units.time
        )

    def check_step_stable(self, tolerance: float = 1e-6) -> float:
        """Raise UnstableStepError if the physics step is too long for the explicit
        springs; return the step's spectral radius."""
        rho = self.explicit_step_spectral_radius()
        if rho > 1.0 + tolerance:
            raise UnstableStepError(
                f"engine.physics_dt = {self.physics_dt!r} s is too long for the explicit "
                f"springs: one step amplifies the fastest mode by {rho:.3f} (> 1). Shorten "
                f"engine.physics_dt, or lower the stiffness/damping constants in robot.* "
                f"(robot.body_stiffness_profile, robot.body_damping_profile included)"
            )
        return rho

    def engine_parameters(self) -> dict:
        """PyBullet's own view of its parameters, plus the ones it does not report."""
        params = dict(pybullet.getPhysicsEngineParameters(physicsClientId=self.client))
        params.update(
            engine="pybullet",
            contactBreakingThreshold=self.engine_cfg.contact_breaking_threshold * self.units.length,
            enableConeFriction=0,
            maxJointVelocity={"sliding": self._v_clamps[0], "rotating": self._v_clamps[1]},
            gravity=[g * self.units.acceleration for g in self._gravity],
            pybullet_api_version=pybullet.getAPIVersion(physicsClientId=self.client),
        )
        return params

    def link_frame_positions(self) -> np.ndarray:
        """World positions (x, y, z) of every link frame, engine units (n_joints, 3).
        For tests that check the kinematics and the plane against the engine itself."""
        states = pybullet.getLinkStates(
            self.robot_id, self._all, computeForwardKinematics=True, physicsClientId=self.client
        )
        return np.array([s[4] for s in states])

    def close(self) -> None:
        if self.client >= 0 and pybullet.isConnected(self.client):
            pybullet.disconnect(self.client)
        self.client = -1

    def __enter__(self) -> PybulletWorld:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
