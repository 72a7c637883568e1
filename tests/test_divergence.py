"""Divergence: the run stops, keeps what it recorded and says why."""

import json

import numpy as np
import pandas as pd
import pytest
from conftest import run_cli

from centipede.config import RobotConfig, SimConfig
from centipede.divergence import divergence_reason
from centipede.engine import ContactReading, DeepestContact
from centipede.kinematics import JointCoordinates, forward_kinematics

ROBOT = RobotConfig(n_legs=4)
SIM = SimConfig()


def _state(**changes):
    n = ROBOT.n_legs
    q = dict(
        root=np.array([0.0, 9e-3, 0.0]),
        pitch=np.zeros(n - 1),
        hip=np.zeros(n),
        leg=np.full(n, 8e-3),
    )
    q.update(changes)
    q = JointCoordinates(**q)
    qd = JointCoordinates(root=np.zeros(3), pitch=np.zeros(n - 1), hip=np.zeros(n), leg=np.zeros(n))
    contacts = ContactReading(foot=np.zeros(n), body=np.zeros(2 * n + 1), max_penetration=0.0)
    return q, qd, forward_kinematics(ROBOT, q), contacts


def test_a_physical_state_passes():
    q, qd, pose, c = _state()
    assert divergence_reason(q, qd, pose, c, ROBOT, SIM) is None


def test_each_check_names_what_and_where():
    q, qd, pose, c = _state(hip=np.array([0.0, np.nan, 0.0, 0.0]))
    assert (
        divergence_reason(q, qd, pose, c, ROBOT, SIM) == "non-finite joint position at hip of leg 2"
    )
    q, qd, pose, c = _state()
    fast = JointCoordinates(
        root=qd.root, pitch=qd.pitch, hip=np.array([0.0, 0.0, 995.0, 0.0]), leg=qd.leg
    )
    assert divergence_reason(q, fast, pose, c, ROBOT, SIM) == (
        "hip of leg 3 reached the engine's velocity clamp (|v| = 995 rad/s, "
        "sim.max_angular_joint_velocity = 1000)"
    )
    deep = ContactReading(foot=c.foot, body=c.body, max_penetration=1e-3)
    assert "0.001 m deep in the ground" in divergence_reason(q, qd, pose, deep, ROBOT, SIM)
    q, qd, pose, c = _state(pitch=np.array([0.0, 2.0, 0.0]))
    assert divergence_reason(q, qd, pose, c, ROBOT, SIM).startswith("segment 3 is upside down")
    q, qd, pose, c = _state(leg=np.array([8e-3, 8e-3, 8e-3, 0.05]))
    assert divergence_reason(q, qd, pose, c, ROBOT, SIM).startswith("leg 4 has length")


def test_a_penetration_names_the_point_and_piece_the_engine_locates():
    """The engine is asked where the deepest point is only when the penetration is
    the reason (not on a healthy step, nor when another check fails first)."""
    asked = []

    def locate():
        asked.append(1)
        return DeepestContact(point="L_7", piece="block_2", x=0.0912, z=0.00048, depth=4.9e-4)

    q, qd, pose, c = _state()
    assert divergence_reason(q, qd, pose, c, ROBOT, SIM, locate) is None
    deep = ContactReading(foot=c.foot, body=c.body, max_penetration=4.9e-4)
    assert divergence_reason(q, qd, pose, deep, ROBOT, SIM, locate) == (
        "a robot point is 0.00049 m deep in the ground at L_7 in piece 'block_2' "
        "(x = 0.09120 m, z = 0.000480 m) (limit sim.max_penetration = 0.0003 m)"
    )
    nan_q, *_ = _state(hip=np.array([0.0, np.nan, 0.0, 0.0]))
    assert divergence_reason(nan_q, qd, pose, deep, ROBOT, SIM, locate).startswith("non-finite")
    assert len(asked) == 1
    assert divergence_reason(q, qd, pose, deep, ROBOT, SIM, lambda: None) == (
        "a robot point is 0.00049 m deep in the ground (limit sim.max_penetration = 0.0003 m)"
    )


@pytest.mark.parametrize(
    "role, k, name",
    [
        ("root", 0, "root_x"),
        ("root", 1, "root_z"),
        ("root", 2, "root_pitch"),
        ("pitch", 2, "pitch joint T_4"),
        ("hip", 3, "hip of leg 4"),
        ("leg", 1, "leg of leg 2"),
    ],
)
def test_a_non_finite_velocity_anywhere_is_a_divergence(role, k, name):
    """Every joint velocity is checked, not only the largest: Python's ``max`` returns
    its first argument when a later one is NaN (``max(0.0, nan) == 0.0``), so a check
    taking the max of the root's speeds would pass a NaN vertical speed."""
    q, qd, pose, c = _state()
    values = {r: getattr(qd, r).copy() for r in ("root", "pitch", "hip", "leg")}
    values[role][k] = np.nan
    bad = JointCoordinates(**values)
    assert divergence_reason(q, bad, pose, c, ROBOT, SIM) == f"non-finite joint velocity at {name}"


def test_a_run_that_hits_the_velocity_clamp_stops_and_keeps_its_data(tmp_path):
    """A clamp of 20 rad/s on the rotating joints is above V_stance and V_swing (5 rad/s)
    but below V_landing (15 rad/s) plus the spring's catch-up, so the robot walks until
    a leg lands fast: the run must stop there with complete, readable files."""
    out = tmp_path / "run"
    res = run_cli(
        "robot.n_legs=6",
        "sim.duration=5",
        "sim.max_angular_joint_velocity=20",
        f"hydra.run.dir={out}",
    )
    assert res.returncode == 0, res.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "diverged"
    assert "reached the engine's velocity clamp" in summary["reason"]
    assert 0.0 < summary["t_stop"] < 5.0
    assert summary["samples"] > 1
    legs = pd.read_parquet(out / "legs.parquet")
    assert legs["t"].max() == pytest.approx(summary["t_stop"])
    assert summary["sim_time"] == pytest.approx(summary["t_stop"])
    assert json.loads((out / "manifest.json").read_text())["status"] == "diverged"
    assert not list(out.glob("*.partial"))
