"""The random initial state of Section 4: seeded, both phases, feet never crossing; and
the predetermined gait's, its clock's own pose at a seeded start."""

import numpy as np
import pytest
from conftest import compose_config

from centipede.baseline import PredeterminedGait, clock_cycle
from centipede.config import BaselineConfig, ControllerConfig, RobotConfig
from centipede.controller import SensorSnapshot
from centipede.initial_state import clock_initial_state, random_initial_state
from centipede.kinematics import forward_kinematics
from centipede.simulation import run
from terrains import build_terrain
from terrains.config import TerrainConfig

ROBOT, CTRL, TERRAIN = RobotConfig(), ControllerConfig(), build_terrain(TerrainConfig())
BASELINE = BaselineConfig()


def _draw(seed):
    return random_initial_state(ROBOT, CTRL, TERRAIN, np.random.default_rng(seed), 1e-5)


def test_same_seed_same_state_other_seed_other_state():
    a, b, c = _draw(7), _draw(7), _draw(8)
    np.testing.assert_array_equal(a.x_l, b.x_l)
    np.testing.assert_array_equal(a.phase, b.phase)
    assert not np.array_equal(a.x_l, c.x_l)


def test_feet_within_stroke_in_order_and_lowest_foot_just_above_ground():
    for seed in range(50):
        s = _draw(seed)
        assert np.all((s.x_l >= -CTRL.x_pep) & (s.x_l <= CTRL.x_aep))
        pose = forward_kinematics(ROBOT, s.pose)
        np.testing.assert_allclose(pose.x_l, s.x_l, atol=1e-15)
        assert np.all(np.diff(pose.r_l[:, 0]) < 0), "a foot crossed its neighbour"
        lowest = pose.r_l[:, 1].min() - ROBOT.foot_radius
        assert abs(lowest - 1e-5) < 1e-12


def test_phases_are_a_fair_coin():
    phases = np.concatenate([_draw(seed).phase for seed in range(100)])
    assert set(np.unique(phases)) == {0, 1}
    # 2000 fair draws: the stance share is within 4 standard deviations (±0.045) of 1/2
    assert abs(phases.mean() - 0.5) < 0.045


def test_long_robots_draw_the_same_distribution_leg_by_leg():
    """Beyond REJECTION_MAX_LEGS the feet are drawn from exact conditionals instead of by
    rejection. On a size both can draw (5 legs), the two samplers' marginals agree (two-
    sample Kolmogorov–Smirnov, 4000 draws each, p > 0.001 for every leg: a sampler that
    ignored the constraint or tilted it by a tenth of the stroke fails at p < 1e-6), and
    100 legs come out non-crossing within the stroke."""
    from scipy.stats import ks_2samp

    from centipede.initial_state import sample_foot_positions, sample_foot_positions_sequential

    rng = np.random.default_rng(11)
    args = (5, 4.6e-3, 4.6e-3, 4e-3)
    a = np.array([sample_foot_positions(rng, *args) for _ in range(4000)])
    b = np.array([sample_foot_positions_sequential(rng, *args) for _ in range(4000)])
    for leg in range(5):
        assert ks_2samp(a[:, leg], b[:, leg]).pvalue > 1e-3
    x = sample_foot_positions_sequential(rng, 100, 4.6e-3, 4.6e-3, 4e-3)
    assert np.all(x[1:] < x[:-1] + 4e-3)
    assert np.all((x >= -4.6e-3) & (x <= 4.6e-3))


def _clock_draw(seed):
    return clock_initial_state(ROBOT, BASELINE, TERRAIN, np.random.default_rng(seed), 1e-5)


def test_the_predetermined_gait_starts_in_the_pose_its_clock_commands_first():
    """No jump at the first control step: the clock's command at t = 0 is exactly the
    initial state's natural angles (the hip coordinates the robot settles at), lengths
    and phases, and no leg changes phase. (A random initial state moved natural angles
    by up to the whole 1.22 rad stroke in 1 ms, which on MuJoCo pressed a foot 0.3 mm
    into the ground at t = 2 ms on seeds 0, 5 and 7.)"""
    for seed in range(20):
        s = _clock_draw(seed)
        gait = PredeterminedGait(
            BaselineConfig(),
            ROBOT.n_legs,
            ROBOT.leg_length_min,
            ROBOT.leg_length_max,
            start=s.clock_start,
        )
        n = ROBOT.n_legs
        out = gait.step(
            SensorSnapshot(np.zeros(n), np.zeros(n), np.zeros((n, 2)), np.zeros((n, 2)))
        )
        np.testing.assert_array_equal(out.natural_angle, s.pose.hip)
        np.testing.assert_array_equal(out.length, s.natural_length)
        np.testing.assert_array_equal(out.phase, s.phase)
        assert out.transitions.leg.size == 0
        pose = forward_kinematics(ROBOT, s.pose)
        np.testing.assert_allclose(pose.x_l, s.x_l, atol=1e-15)
        assert abs(pose.r_l[:, 1].min() - ROBOT.foot_radius - 1e-5) < 1e-12


def test_the_clock_start_is_drawn_from_the_seed():
    """Same seed, same start; 100 seeds spread it over the cycle (uniform: the mean of
    100 draws within 4 standard deviations, ±0.115, of ½; every tenth of it hit)."""
    starts = np.array([_clock_draw(seed).clock_start for seed in range(100)])
    assert _clock_draw(3).clock_start == starts[3]
    assert np.all((starts >= 0) & (starts < 1)) and len(set(starts)) == 100
    assert abs(starts.mean() - 0.5) < 0.115
    assert set(np.floor(10 * starts).astype(int)) == set(range(10))
    assert _draw(3).clock_start is None  # the reflex law has no clock


def test_a_started_clock_is_that_many_cycles_ahead():
    """With the head ``start`` cycles in at t = 0, it reaches the end of its cycle (and
    touches down: stance begins at 0) after (1 − start) periods; the leg behind a lag
    later."""
    cfg = BaselineConfig()
    np.testing.assert_allclose(
        clock_cycle(cfg, 3, 0.0, 0.3), [0.3, 0.3 - 0.225, (0.3 - 0.45) % 1.0], rtol=1e-15
    )
    np.testing.assert_allclose(
        clock_cycle(cfg, 2, 0.7 * cfg.period, 0.3), [0.0, 1.0 - 0.225], atol=1e-12
    )
    same = clock_cycle(cfg, 20, 1.234, 0.0)
    np.testing.assert_array_equal(same, (1.234 / cfg.period - np.arange(20) * 0.225) % 1.0)


@pytest.mark.parametrize("seed", [0, 5, 7])
def test_the_baseline_takes_its_first_steps_on_mujoco(seed, tmp_path):
    """Seeds 0, 5 and 7 of every study grid stopped at t = 2 ms ("a robot point
    0.000305 m deep", sim.max_penetration 0.3 mm) when the clock started from the
    random state; started in its own pose the robot walks on (0.1 s: the first swing
    of a quarter of the legs)."""
    cfg = compose_config("engine=mujoco", "controller=baseline", f"seed={seed}", "sim.duration=0.1")
    summary = run(cfg, tmp_path)
    assert summary["status"] == "ok", summary["reason"]
