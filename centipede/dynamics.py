"""Joint-space mass matrix of the planar robot, in numpy.

The robot is point masses on a planar chain (`centipede.engine.urdf`): T_i and C_i on
segment i (T_N+1 on the last), a foot on each leg; each point is a small solid sphere
whose spin adds 2/5·m·r² about y to its link. The kinetic energy is

    ½ Σ_points m_p |ṙ_p|²  +  ½ Σ_links I_link ω_link²,

so M = Σ_p m_p J_pᵀ J_p + Σ_links I_link w_linkᵀ w_link with J_p the (2, n) Jacobian of
point p and w_link the row of ones over the revolute joints above the link (constant).
For a revolute joint at r_J (axis +y), ∂r_p/∂q = (z_p − z_J, −(x_p − x_J)) for every
point below it; for the leg's prismatic joint it is the leg's unit vector.

Coordinates are in role order: root x, root z, root pitch, pitch_2 … pitch_N,
hip_1 … hip_N, leg_1 … leg_N (3N + 2). Any consistent units work (engine units give an
engine-unit matrix). A test checks it against PyBullet's own ``calculateMassMatrix``;
the implicit springs of `centipede.engine.world` use it every physics step, so what
does not change with the pose is computed once.
"""

from __future__ import annotations

import numpy as np

from centipede.kinematics import BodyPose


class MassMatrix:
    """M(pose) for one robot. Masses and radii in the caller's units.

    Point order: T_1, C_1, …, T_N, C_N, T_N+1 (body), then L_1 … L_N (feet).
    """

    def __init__(self, n_legs: int, mass_t: float, mass_c: float, mass_foot: float,
                 body_radius: float, foot_radius: float) -> None:
        n = self.n_legs = n_legs
        self.n_dof = 3 * n + 2
        self.i_pitch = 3 + np.arange(n - 1)
        self.i_hip = 3 + (n - 1) + np.arange(n)
        self.i_leg = 3 + (n - 1) + n + np.arange(n)
        n_body = 2 * n + 1
        body_seg = np.minimum(np.arange(n_body) // 2, n - 1)
        body_mass = np.where(np.arange(n_body) % 2 == 0, mass_t, mass_c)
        seg = np.concatenate((body_seg, np.arange(n)))
        self.n_pts = n_body + n
        self.sqrt_mass = np.sqrt(np.concatenate((body_mass, np.full(n, mass_foot))))
        # revolute columns and which points each one moves
        self.rev_cols = np.concatenate(([2], self.i_pitch, self.i_hip))
        below_root = np.ones((self.n_pts, 1), dtype=bool)
        below_pitch = seg[:, None] >= np.arange(1, n)[None, :]
        foot_of = np.where(np.arange(self.n_pts) >= n_body, seg, -1)
        below_hip = foot_of[:, None] == np.arange(n)[None, :]
        self.below = np.hstack((below_root, below_pitch, below_hip)).astype(float)
        self.feet = np.arange(n_body, self.n_pts)
        # spin of the spheres: constant, as w does not depend on the pose
        spin_seg = 0.4 * body_radius**2 * np.bincount(body_seg, weights=body_mass, minlength=n)
        spin_foot = np.full(n, 0.4 * mass_foot * foot_radius**2)
        w = np.zeros((2 * n, self.n_dof))
        w[:, 2] = 1.0
        upstream = np.arange(1, n)[None, :] <= np.arange(n)[:, None]
        w[:n, self.i_pitch] = upstream
        w[n:, self.i_pitch] = upstream
        w[n + np.arange(n), self.i_hip] = 1.0
        self.spin = (w * np.concatenate((spin_seg, spin_foot))[:, None]).T @ w
        self._jx = np.zeros((self.n_pts, self.n_dof))
        self._jz = np.zeros((self.n_pts, self.n_dof))
        self._jx[:, 0] = 1.0
        self._jz[:, 1] = 1.0
        self._points = np.empty((self.n_pts, 2))

    def __call__(self, pose: BodyPose, leg_angle: np.ndarray) -> np.ndarray:
        """M (3N+2, 3N+2) in role order; ``leg_angle`` (N,) = ψ_i + θ_i (rad)."""
        n = self.n_legs
        p = self._points
        p[0:2 * n + 1:2] = pose.r_t
        p[1:2 * n:2] = pose.r_c
        p[2 * n + 1:] = pose.r_l
        pivots = np.vstack((pose.r_t[:1], pose.r_t[1:n], pose.r_c))
        jx, jz = self._jx, self._jz
        jx[:, self.rev_cols] = self.below * (p[:, 1:2] - pivots[None, :, 1])
        jz[:, self.rev_cols] = self.below * (pivots[None, :, 0] - p[:, 0:1])
        jx[self.feet, self.i_leg] = -np.sin(leg_angle)
        jz[self.feet, self.i_leg] = -np.cos(leg_angle)
        ax = jx * self.sqrt_mass[:, None]
        az = jz * self.sqrt_mass[:, None]
        return ax.T @ ax + az.T @ az + self.spin
