"""Exact behaviour of today's `centipede.config.validate` where the mutation campaign
found no test (issue 15, docs/testing.md "Mutation campaign", sixth pass): the terrain
checks made against the robot (slope, bumps, profiles, scaffold, patches), the lost
legs, the load, the engine settings, the helpers (`physics_step`, `max_legs`,
`supported_legs`, `lost_leg_numbers`, `robot_dof`, `as_dict`).

Each refusal is checked whole: the field named, the value reported and the text of the
allowed range (the numbers in it computed from the config), so a dropped check, a
turned comparison, another field or a garbled message fails. Each boundary is checked
on both sides: EPS = 1e-9 of the quantity's unit is far below every physical scale here
and far above the rounding of the comparisons. Built from the dataclass defaults (no
Hydra composition): the file runs in about a second.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import replace
from pathlib import Path

import pytest

from centipede.config import (
    BODY_STIFFNESS_STEP_LIMIT,
    MAX_PHYSICS_STEPS,
    MAX_SETTLE_TIME,
    MAX_SOLVER_ITERATIONS,
    MIN_PHYSICS_DT,
    PYBULLET_MAX_LEGS,
    PYBULLET_MIN_CONTACT_DAMPING,
    BaselineConfig,
    ConfigError,
    ControllerConfig,
    LegLossEvent,
    MujocoConfig,
    PybulletConfig,
    RobotConfig,
    RunConfig,
    SimConfig,
    as_dict,
    lost_leg_numbers,
    max_legs,
    physics_step,
    robot_dof,
    robot_mass,
    supported_legs,
    validate,
)
from terrains.config import BumpsConfig, PatchConfig, ProfileConfig, ScaffoldConfig, TerrainConfig

EPS = 1e-9
R, C, S = RobotConfig(), ControllerConfig(), SimConfig()
#: The default robot's weight (N): 2.2 g under 9.81 m/s².
WEIGHT = robot_mass(R) * S.gravity


def cfg(robot=None, controller=None, sim=None, terrain=None, engine=None) -> RunConfig:
    return RunConfig(
        robot=replace(R, **(robot or {})),
        controller=controller if controller is not None else C,
        sim=replace(S, **(sim or {})),
        terrain=terrain if terrain is not None else TerrainConfig(),
        engine=engine if engine is not None else PybulletConfig(),
    )


def refusal(run: RunConfig) -> ConfigError:
    with pytest.raises(ConfigError) as err:
        validate(run)
    return err.value


def refused(run: RunConfig, field: str, value, allowed: str) -> None:
    """``validate`` refuses ``run`` naming ``field``, reporting ``value`` and saying
    exactly ``allowed``."""
    err = refusal(run)
    assert (err.field_name, err.allowed) == (field, allowed)
    assert err.value == value
    assert str(err) == f"invalid config: {field} = {value!r}; allowed: {allowed}"


# --- terrain against the robot -------------------------------------------------------


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_slope_is_bounded_by_the_foot_friction_either_way(sign):
    """Coulomb: a standing robot holds on a slope only if tan|slope| < μ_foot. With
    μ = 0.5 the bound is atan(0.5) = 0.4636 rad, below MAX_SLOPE (30° = 0.5236 rad), so
    it is the robot's check that binds; up and down slopes alike (|slope|)."""
    limit = math.atan(0.5)
    bad = cfg({"foot_friction": 0.5}, terrain=TerrainConfig(slope=sign * (limit + EPS)))
    refused(
        bad,
        "terrain.slope",
        sign * (limit + EPS),
        f"|slope| < atan(robot.foot_friction) = {limit!r} rad "
        f"(steeper, the standing robot slides down)",
    )
    validate(cfg({"foot_friction": 0.5}, terrain=TerrainConfig(slope=sign * (limit - EPS))))


def test_a_slope_exactly_at_the_friction_limit_is_refused():
    """tan|slope| = μ_foot is the edge of sliding (Coulomb's strict <): μ is taken as
    tan(0.4) itself, so the comparison is exact in floating point."""
    err = refusal(cfg({"foot_friction": math.tan(0.4)}, terrain=TerrainConfig(slope=0.4)))
    assert (err.field_name, err.value) == ("terrain.slope", 0.4)


def test_level_ground_needs_no_foot_friction():
    """tan 0 = 0 is not < μ = 0, but level ground asks nothing of the feet: the check
    is made only on a slope."""
    validate(cfg({"foot_friction": 0.0}))


def test_a_bump_may_be_as_tall_as_the_longest_leg():
    limit = R.leg_length_max
    bumps = BumpsConfig(count=1, height=limit + EPS, length=0.02, spacing=0.04)
    refused(
        cfg(terrain=bumps),
        "terrain.height",
        limit + EPS,
        f"≤ robot.leg_length_max = {limit!r}",
    )
    validate(cfg(terrain=replace(bumps, height=limit)))


def _profile(tmp_path: Path, rows: list[tuple[float, float]]) -> ProfileConfig:
    text = "# a hand-made ground (m)\nx,height\n" + "".join(f"{x!r},{h!r}\n" for x, h in rows)
    path = tmp_path / "ground.csv"
    path.write_text(text)
    return ProfileConfig(path=str(path))


def test_a_profile_rise_as_tall_as_the_longest_leg_is_accepted(tmp_path):
    """0.011 m over 0.02 m: a slope of 0.55, inside MAX_SLOPE's tan 30° = 0.577."""
    validate(cfg(terrain=_profile(tmp_path, [(0.0, 0.0), (0.02, R.leg_length_max)])))


def test_the_largest_profile_step_is_refused_naming_its_line(tmp_path):
    """The steps are |Δheight| between neighbours, drops included: here a rise of
    12 mm (file line 4) and a drop of 13 mm (line 6), both taller than the 11 mm leg;
    the drop, the largest, is named with its line (comment and header counted) and its
    height."""
    terrain = _profile(tmp_path, [(0.0, 0.0), (0.03, 0.012), (0.06, 0.012), (0.09, -0.001)])
    refused(
        cfg(terrain=terrain),
        "terrain.path line 6",
        -0.001,
        f"a rise from the previous sample ≤ robot.leg_length_max = {R.leg_length_max!r} m "
        f"(taller, no foot reaches the ground before it)",
    )


def test_a_profile_drop_alone_is_refused(tmp_path):
    terrain = _profile(tmp_path, [(0.0, 0.0), (0.03, -0.012)])
    assert refusal(cfg(terrain=terrain)).field_name == "terrain.path line 4"


def test_scaffold_restore_bounds_come_from_the_robot_and_the_sim():
    """The restored block may rise at most a leg (higher, no foot reaches it) and press
    into a foot at most the penetration the divergence check stops at."""
    s = ScaffoldConfig()
    refused(
        cfg(terrain=replace(s, restore_max_rise=R.leg_length_max + EPS)),
        "terrain.restore_max_rise",
        R.leg_length_max + EPS,
        f"≤ robot.leg_length_max = {R.leg_length_max!r}",
    )
    refused(
        cfg(terrain=replace(s, restore_max_press=S.max_penetration + EPS)),
        "terrain.restore_max_press",
        S.max_penetration + EPS,
        f"≤ sim.max_penetration (deeper is reported as a divergence) = {S.max_penetration!r}",
    )
    validate(
        cfg(
            terrain=replace(
                s, restore_max_rise=R.leg_length_max, restore_max_press=S.max_penetration
            )
        )
    )


# --- patches ---------------------------------------------------------------------------


def test_a_friction_patch_needs_a_foot_coefficient():
    """The patch scales the robot's coefficients by terrain.friction / μ_foot: μ_foot = 0
    is refused with a friction set, and accepted on a soft patch with none."""
    refused(
        cfg({"foot_friction": 0.0}, terrain=PatchConfig(friction=0.2)),
        "robot.foot_friction",
        0.0,
        "> 0 with terrain.friction set (the patch scales the robot's coefficients "
        "by terrain.friction / robot.foot_friction)",
    )
    soft = PatchConfig(friction=None, stiffness=1e3, damping=1.0)
    validate(cfg({"foot_friction": 0.0}, terrain=soft))
    validate(cfg({"foot_friction": EPS}, terrain=PatchConfig(friction=0.2)))


def test_a_soft_patch_holds_the_whole_weight_on_one_foot_within_the_penetration():
    """weight / k < sim.max_penetration: the default robot (21.9 mN) on one foot sinks
    less than 0.3 mm for k above 72.9 N/m."""
    limit = WEIGHT / S.max_penetration
    soft = PatchConfig(friction=None, stiffness=limit * (1 - 1e-6), damping=1.0)
    refused(
        cfg(terrain=soft),
        "terrain.stiffness",
        limit * (1 - 1e-6),
        f"> the robot's weight / sim.max_penetration = {limit!r} N/m (softer, the robot "
        f"standing on one foot sinks deeper than the penetration that stops a run)",
    )
    validate(cfg(terrain=replace(soft, stiffness=limit * (1 + 1e-6))))


def test_a_sinking_exactly_equal_to_the_penetration_is_refused():
    """Strict: a foot sunk exactly sim.max_penetration is already stopped as a solver
    failure. k = weight / max_penetration divides back to exactly 0.3 mm here."""
    k = WEIGHT / S.max_penetration
    assert WEIGHT / k == S.max_penetration
    err = refusal(cfg(terrain=PatchConfig(friction=None, stiffness=k, damping=1.0)))
    assert (err.field_name, err.value) == ("terrain.stiffness", k)


@pytest.mark.parametrize("stiffness", [0.5, 1.0])
def test_a_stiffness_below_one_newton_per_metre_is_checked_too(stiffness):
    """0.5 N/m would sink the 21.9 mN robot by 44 mm: refused like any too soft patch."""
    err = refusal(cfg(terrain=PatchConfig(friction=None, stiffness=stiffness, damping=1.0)))
    assert (err.field_name, err.value) == ("terrain.stiffness", stiffness)
    assert err.allowed.startswith("> the robot's weight / sim.max_penetration")


def test_a_zero_stiffness_is_refused_by_the_terrain_check_not_divided_by():
    err = refusal(cfg(terrain=PatchConfig(friction=None, stiffness=0.0, damping=1.0)))
    assert (err.field_name, err.value, err.allowed) == ("terrain.stiffness", 0.0, "> 0 N/m")


def test_a_stiffness_refusal_depends_on_the_weight():
    """Twice the gravity, twice the weight: a patch that held the robot no longer does."""
    k = 1.5 * WEIGHT / S.max_penetration
    soft = PatchConfig(friction=None, stiffness=k, damping=1.0)
    validate(cfg(terrain=soft))
    err = refusal(cfg(sim={"gravity": 2 * S.gravity}, terrain=soft))
    assert err.field_name == "terrain.stiffness"
    err = refusal(cfg({"mass_c": 2 * R.mass_c}, terrain=soft))
    assert err.field_name == "terrain.stiffness"


@pytest.mark.parametrize("damping", [0.0, PYBULLET_MIN_CONTACT_DAMPING * (1 - 1e-6)])
def test_pybullet_refuses_a_patch_damping_below_its_links_own(damping):
    """PyBullet adds the robot links' own contact damping (1e-4 N·s/m) to a piece's:
    less cannot be given. MuJoCo takes any damping ≥ 0."""
    soft = PatchConfig(friction=None, stiffness=1e3, damping=damping)
    refused(
        cfg(terrain=soft),
        "terrain.damping",
        damping,
        f"≥ {PYBULLET_MIN_CONTACT_DAMPING} N·s/m on engine=pybullet (the robot links' "
        f"own contact damping, which Bullet adds to the piece's)",
    )
    validate(cfg(terrain=soft, engine=MujocoConfig()))


def test_pybullet_accepts_a_patch_damping_equal_to_its_links_own():
    validate(
        cfg(terrain=PatchConfig(friction=None, stiffness=1e3, damping=PYBULLET_MIN_CONTACT_DAMPING))
    )


# --- MuJoCo's settings -----------------------------------------------------------------

M = MujocoConfig()


def mujoco(**kw) -> RunConfig:
    return cfg(engine=replace(M, **kw))


@pytest.mark.parametrize(
    "name, bad, choices",
    [
        ("integrator", "rk4", "euler | implicit | implicitfast"),
        ("solver", "Newton", "newton | cg | pgs"),
        ("cone", "", "pyramidal | elliptic"),
        ("jacobian", "none", "dense | sparse | auto"),
        ("tree_root", "tail", "head | middle"),
    ],
)
def test_mujoco_choices_are_refused_with_the_value_and_the_list(name, bad, choices):
    refused(mujoco(**{name: bad}), f"engine.{name}", bad, choices)


@pytest.mark.parametrize("name", ["iterations", "ls_iterations"])
def test_mujoco_iterations_run_from_one_to_the_bound(name):
    """At least one solver iteration; at most MAX_SOLVER_ITERATIONS (bounded work)."""
    N = MAX_SOLVER_ITERATIONS
    for bad in (0, N + 1):
        refused(mujoco(**{name: bad}), f"engine.{name}", bad, f"an integer in [1, {N}]")
    for good in (1, N):
        validate(mujoco(**{name: good}))


def test_mujoco_impedance_lies_in_the_open_unit_interval_and_rises():
    """solimp: 0 < dmin ≤ dmax < 1 (MuJoCo's impedance is a fraction); the value
    reported is the pair."""
    for dmin, dmax in ((0.0, 0.95), (0.9, 1.0), (0.9, 1.5), (0.95, 0.9)):
        refused(
            mujoco(contact_dmin=dmin, contact_dmax=dmax),
            "engine.contact_dmin",
            (dmin, dmax),
            "0 < contact_dmin ≤ contact_dmax < 1",
        )
    validate(mujoco(contact_dmin=0.9, contact_dmax=0.9))
    validate(mujoco(contact_dmin=EPS, contact_dmax=1.0 - EPS))


def test_mujoco_contact_time_constant_is_at_least_two_physics_steps():
    """MuJoCo raises a time constant below 2·dt to 2·dt without a word: refused."""
    dt = M.physics_dt
    refused(
        mujoco(contact_timeconst=2.0 * dt - EPS),
        "engine.contact_timeconst",
        2.0 * dt - EPS,
        f"≥ 2·engine.physics_dt = {2.0 * dt!r} (MuJoCo would silently raise it to that)",
    )
    validate(mujoco(contact_timeconst=2.0 * dt))
    validate(mujoco(contact_timeconst=2.5 * dt))


# --- the time line ---------------------------------------------------------------------

P = PybulletConfig()


def test_the_shortest_physics_step_is_accepted_and_one_below_is_refused():
    """MIN_PHYSICS_DT = 1 µs itself is allowed (a 1.2 s run: 1.2e6 steps, within the
    bounded work); below, refused reporting the step."""
    short = {"duration": 1.0}
    validate(cfg(sim=short, engine=replace(P, physics_dt=MIN_PHYSICS_DT)))
    refused(
        cfg(sim=short, engine=replace(P, physics_dt=MIN_PHYSICS_DT * (1 - 1e-6))),
        "engine.physics_dt",
        MIN_PHYSICS_DT * (1 - 1e-6),
        f"≥ MIN_PHYSICS_DT = {MIN_PHYSICS_DT} s",
    )


@pytest.mark.parametrize(
    "field, value, allowed",
    [
        (
            "initial_clearance",
            C.l_bar + EPS,
            f"≤ controller.l_bar (placed, not dropped) = {C.l_bar!r}",
        ),
        ("settle_time", MAX_SETTLE_TIME + EPS, f"≤ MAX_SETTLE_TIME (s) = {MAX_SETTLE_TIME!r}"),
        (
            "max_penetration",
            R.foot_radius + EPS,
            f"≤ robot.foot_radius (deeper, a foot's centre is in the ground) = {R.foot_radius!r}",
        ),
    ],
)
def test_sim_upper_bounds_name_what_bounds_them(field, value, allowed):
    refused(cfg(sim={field: value}), f"sim.{field}", value, allowed)
    validate(cfg(sim={field: value - EPS}))


def test_a_record_interval_too_long_to_divide_is_refused_not_overflowed():
    """1e308 / 1e-3 overflows to inf: no whole multiple to round to (round(inf) would
    raise OverflowError, not a refusal)."""
    refused(
        cfg(sim={"record_dt": 1e308}),
        "sim.record_dt",
        1e308,
        f"a whole multiple of sim.control_dt = {S.control_dt!r}",
    )


def test_a_control_step_just_short_of_the_physics_step_is_refused():
    """0.9999995 physics steps: within the 1e-6 rounding tolerance of 1, but less than
    one step."""
    dt = P.physics_dt * (1 - 5e-7)
    refused(
        cfg(sim={"control_dt": dt, "record_dt": 10 * dt}),
        "sim.control_dt",
        dt,
        f"a whole multiple of engine.physics_dt = {P.physics_dt!r}",
    )


def test_the_whole_multiple_tolerance_is_relative_to_the_ratio():
    """5.0000025 physics steps per control step: off by 2.5e-6 steps, inside the
    tolerance 1e-6 × 5 = 5e-6 (relative), so accepted; 5.00001 steps (off by 1e-5) is
    refused."""
    validate(cfg(sim={"control_dt": 5 * P.physics_dt * (1 + 5e-7), "record_dt": 1e-2}))
    bad = 5 * P.physics_dt * (1 + 2e-6)
    assert refusal(cfg(sim={"control_dt": bad})).field_name == "sim.control_dt"


def test_exactly_the_most_physics_steps_is_accepted():
    """(0 + 2000 s) / 0.2 ms = 1e7 steps exactly = MAX_PHYSICS_STEPS; one record
    interval more is refused."""
    assert 2000.0 / P.physics_dt == MAX_PHYSICS_STEPS
    validate(cfg(sim={"settle_time": 0.0, "duration": 2000.0}))
    err = refusal(cfg(sim={"settle_time": 0.0, "duration": 2000.01}))
    assert (err.field_name, err.value) == ("sim.duration", 2000.01)


# --- the body's pitch springs ----------------------------------------------------------


def test_a_profile_of_the_wrong_length_is_reported_whole():
    profile = [1.0] * (R.n_legs - 2)
    refused(
        cfg({"body_damping_profile": profile}),
        "robot.body_damping_profile",
        profile,
        f"empty or robot.n_legs − 1 = {R.n_legs - 1} factors (joints T_2 … T_N)",
    )


def test_the_stiffest_spring_may_equal_the_engine_limit():
    """BODY_STIFFNESS_STEP_LIMIT / dt² is allowed itself (≤): 5.2e-11 / (0.2 ms)² =
    1.3e-3 N·m/rad on PyBullet."""
    limit = BODY_STIFFNESS_STEP_LIMIT["pybullet"] / P.physics_dt**2
    validate(cfg({"body_stiffness": limit}))
    refused(
        cfg({"body_stiffness": limit * (1 + 1e-9)}),
        "robot.body_stiffness",
        limit * (1 + 1e-9),
        f"a stiffest pitch spring (robot.body_stiffness × robot.body_stiffness_profile) "
        f"≤ {limit:.3g} N·m/rad, the most engine=pybullet integrates stably at "
        f"engine.physics_dt = {P.physics_dt!r} s (BODY_STIFFNESS_STEP_LIMIT / dt²: shorten "
        f"engine.physics_dt for a stiffer body)",
    )


def test_a_too_stiff_profile_reports_its_stiffest_spring():
    """With a profile the stiffest spring is body_stiffness × its largest factor
    (1e-3 × 2 = 2e-3 N·m/rad > 1.3e-3): the profile is named, with that product."""
    profile = [1.0] * (R.n_legs - 2) + [2.0]
    err = refusal(cfg({"body_stiffness_profile": profile}))
    assert (err.field_name, err.value) == ("robot.body_stiffness_profile", R.body_stiffness * 2.0)


# --- lost legs ---------------------------------------------------------------------------


def test_a_leg_loss_event_that_is_not_an_event_is_refused_whole():
    """A programmatic config may put a plain dict where OmegaConf would have built a
    `LegLossEvent`: refused at its index, reporting it."""
    event = {"t": 1.0, "leg": 3}
    refused(
        cfg({"leg_loss_events": [LegLossEvent(0.5, 2), event]}),
        "robot.leg_loss_events[1]",
        event,
        "an event {t: seconds, leg: leg number}",
    )


def test_lost_leg_numbers_lists_the_start_then_the_events_in_order():
    r = replace(R, lost_legs=[3, 1], leg_loss_events=[LegLossEvent(2.0, 7), LegLossEvent(1.0, 5)])
    assert lost_leg_numbers(r) == [3, 1, 7, 5]
    assert lost_leg_numbers(R) == []


# --- helpers ---------------------------------------------------------------------------


def test_physics_step_is_the_engines_own():
    assert physics_step(cfg()) == ("engine.physics_dt", P.physics_dt)
    assert physics_step(cfg(engine=replace(M, physics_dt=1.25e-4))) == (
        "engine.physics_dt",
        1.25e-4,
    )


def test_robot_sizes_per_engine():
    """PyBullet: 5 … 39 legs (PYBULLET_MAX_LEGS, measured); MuJoCo: 5 … 100 (tested)."""
    assert max_legs() == PYBULLET_MAX_LEGS == 39
    assert supported_legs(cfg()) == (5, 39)
    assert supported_legs(cfg(engine=MujocoConfig())) == (5, 100)


def test_an_engine_without_a_measured_size_range_is_refused():
    run = cfg(engine=replace(P, name="bullet3"))
    with pytest.raises(ConfigError) as err:
        supported_legs(run)
    assert (err.value.field_name, err.value.value) == ("engine", "bullet3")
    assert err.value.allowed == (
        "one of ['mujoco', 'pybullet'] (an engine with a measured robot-size range, SUPPORTED_LEGS)"
    )


def test_robot_dof_counts_root_pitch_and_leg_joints():
    """3 planar root joints + N − 1 pitch joints + 2 per leg: 62 at 20 legs, 119 at
    PyBullet's 39 (the joints PyBullet's 128-DOF state commands still hold), 128 at 42."""
    assert [robot_dof(n) for n in (1, 20, 39, 42)] == [5, 62, 119, 128]


def test_as_dict_is_the_manifest_of_the_whole_tree():
    """Plain dicts and lists all the way down, the same as `dataclasses.asdict` (an
    independent implementation), the leg-loss events included."""
    run = cfg({"lost_legs": [2], "leg_loss_events": [LegLossEvent(1.5, 4)]})
    tree = as_dict(run)
    assert tree == dataclasses.asdict(run)
    assert list(tree) == [f.name for f in dataclasses.fields(RunConfig)]
    assert tree["robot"]["leg_loss_events"] == [{"t": 1.5, "leg": 4}]
    assert tree["robot"]["lost_legs"] == [2]
    assert tree["engine"] == {
        "name": "pybullet",
        "physics_dt": 2.0e-4,
        "solver_iterations": 50,
        "contact_breaking_threshold": 2.0e-5,
    }
    assert as_dict(3.5) == 3.5 and as_dict(None) is None and as_dict("x") == "x"
    assert as_dict([LegLossEvent(0.0, 1), 2]) == [{"t": 0.0, "leg": 1}, 2]


# --- the controller --------------------------------------------------------------------


def test_a_baseline_clock_needs_two_control_steps_per_period():
    """The clock is sampled every control step: a period of exactly 2 steps (2 ms) is
    the shortest accepted."""
    validate(cfg(controller=BaselineConfig(period=2 * S.control_dt)))
    refused(
        cfg(controller=BaselineConfig(period=2 * S.control_dt - EPS)),
        "controller.period",
        2 * S.control_dt - EPS,
        f"≥ 2·sim.control_dt = {2 * S.control_dt!r} s (the clock is sampled every control step)",
    )
    validate(cfg(controller=BaselineConfig(period=2.5 * S.control_dt)))


def test_x_get_refusal_states_both_bounds():
    refused(
        cfg(controller=replace(C, x_get=C.x_aep)),
        "controller.x_get",
        C.x_aep,
        f"< x_aep = {C.x_aep!r} and ≥ −x_pep = {-C.x_pep!r}",
    )


def test_an_unknown_lost_front_neighbour_is_refused_with_the_choices():
    refused(
        cfg(controller=replace(C, lost_front_neighbour="furthest")),
        "controller.lost_front_neighbour",
        "furthest",
        "nearest | none",
    )


@pytest.mark.parametrize("name", ["v_stance", "v_swing", "v_landing"])
def test_a_leg_may_not_sweep_its_whole_range_in_one_control_step(name):
    """hip_angle_limit / control_dt = 1.0 rad / 1 ms = 1000 rad/s is the fastest
    accepted."""
    limit = R.hip_angle_limit / S.control_dt
    validate(cfg(controller=replace(C, **{name: limit})))
    refused(
        cfg(controller=replace(C, **{name: limit + 1.0})),
        f"controller.{name}",
        limit + 1.0,
        f"≤ robot.hip_angle_limit / sim.control_dt (rad/s) = {limit!r}",
    )


@pytest.mark.parametrize(
    "lost, events, field, value, allowed",
    [
        ([21], [], "robot.lost_legs[0]", 21, "a leg number in [1, robot.n_legs = 20] (1 = head)"),
        (
            [2],
            [LegLossEvent(1.0, 0)],
            "robot.leg_loss_events[0].leg",
            0,
            "a leg number in [1, robot.n_legs = 20] (1 = head)",
        ),
        (
            [4],
            [LegLossEvent(1.0, 4)],
            "robot.leg_loss_events[0].leg",
            4,
            "a leg not already lost (each leg is lost once)",
        ),
        (
            list(range(16, 2, -1)),
            [LegLossEvent(1.0, 1), LegLossEvent(2.0, 2)],
            "robot.lost_legs",
            list(range(1, 17)),
            "at most robot.n_legs − 5 = 15 legs lost, with robot.leg_loss_events (fewer than "
            "5 working legs cannot hold the body's pitch)",
        ),
    ],
)
def test_lost_leg_refusals_report_the_leg(lost, events, field, value, allowed):
    """A leg outside 1 … n_legs, a leg lost twice, or more than n_legs − 5 lost (the
    start and the events together, reported sorted)."""
    refused(cfg({"lost_legs": lost, "leg_loss_events": events}), field, value, allowed)


# --- the load --------------------------------------------------------------------------


def test_robot_mass_counts_n_bases_and_feet_and_n_plus_one_pitch_joints():
    """2.23 g for the default robot; 5 · (1 + 2) + 6 · 4 = 39 kg with distinct masses."""
    assert robot_mass(R) == pytest.approx(20 * (6e-5 + 2e-5) + 21 * 3e-5, rel=1e-15)
    r = replace(R, n_legs=5, mass_c=1.0, mass_foot=2.0, mass_t=4.0)
    assert robot_mass(r) == 39.0


def test_a_contact_threshold_equal_to_the_weight_is_refused():
    """No foot carries more than the whole weight; a threshold equal to it (21.9 mN)
    could be sensed only with every other foot in the air: refused (strict)."""
    validate(cfg(controller=replace(C, n_contact=WEIGHT * (1 - 1e-9))))
    refused(
        cfg(controller=replace(C, n_contact=WEIGHT)),
        "controller.n_contact",
        WEIGHT,
        f"< the robot's weight = {WEIGHT!r} N (robot.mass_*, sim.gravity): no foot can sense more",
    )


ROOM = C.l_bar - R.leg_length_min  # 4 mm: what a leg can give between L̄ and its shortest


def test_legs_too_soft_for_the_weight_are_refused_with_the_numbers():
    """0.2 N/m: 20 legs sag 21.9 mN / 4 N/m = 5.5 mm, more than the 4 mm of room."""
    k = 0.2
    sag = WEIGHT / (20 * k)
    refused(
        cfg({"leg_stiffness": k}),
        "robot.mass_c",
        R.mass_c,
        f"a robot weight (robot.mass_*, sim.gravity) < working legs · robot.leg_stiffness · "
        f"(controller.l_bar − robot.leg_length_min) = {20 * k * ROOM!r} N: with every "
        f"working leg down they sag {sag!r} m, more than the {ROOM!r} m a leg can give",
    )


def test_a_sag_of_exactly_the_room_is_refused():
    """k = weight / (20 · room) divides back to a sag of exactly 4 mm (checked)."""
    k = WEIGHT / (20 * ROOM)
    assert WEIGHT / (20 * k) == ROOM
    assert refusal(cfg({"leg_stiffness": k})).field_name == "robot.mass_c"
    validate(cfg({"leg_stiffness": k * (1 + 1e-9)}))


def test_the_load_is_shared_by_the_working_legs_only():
    """0.3 N/m: 20 legs sag 3.6 mm (accepted), the 15 left after 5 losses 4.9 mm
    (refused)."""
    validate(cfg({"leg_stiffness": 0.3}))
    err = refusal(cfg({"leg_stiffness": 0.3, "lost_legs": [2, 4, 6, 8, 10]}))
    assert err.field_name == "robot.mass_c"


# --- unknown keys and non-finite numbers -------------------------------------------------


def test_an_unknown_key_is_refused_with_its_value_and_the_known_fields():
    """What ``+engine.foo=1`` leaves after OmegaConf.to_object: an attribute beyond the
    dataclass fields, named with its path and the schema's fields, sorted."""
    engine = PybulletConfig()
    engine.foo = 1  # type: ignore[attr-defined]
    refused(
        cfg(engine=engine),
        "engine.foo",
        1,
        "a field of PybulletConfig: contact_breaking_threshold, name, physics_dt, "
        "solver_iterations",
    )


def test_unknown_keys_and_non_finite_numbers_inside_lists_are_named_by_index():
    event = LegLossEvent(1.0, 3)
    event.when = 2.0  # type: ignore[attr-defined]
    refused(
        cfg({"leg_loss_events": [LegLossEvent(0.5, 2), event]}),
        "robot.leg_loss_events[1].when",
        2.0,
        "a field of LegLossEvent: leg, t",
    )
    profile = [1.0] * (R.n_legs - 1)
    profile[3] = math.inf
    refused(
        cfg({"body_stiffness_profile": profile}),
        "robot.body_stiffness_profile[3]",
        math.inf,
        "a finite number",
    )


def test_a_control_step_one_part_in_a_billion_short_of_a_physics_step_is_one_step():
    """The tolerance below one physics step is 1e-9 of it, inclusive. A power-of-two
    step (2⁻¹² s ≈ 0.24 ms, on MuJoCo, whose pitch-spring bound allows it) makes the
    ratio exactly 1 − 1e-9 (checked)."""
    dt = 2.0**-12
    control = (1.0 - 1e-9) * dt
    assert control / dt == 1.0 - 1e-9
    run = cfg(
        sim={"control_dt": control, "record_dt": 40 * control},
        engine=replace(M, physics_dt=dt),
    )
    validate(run)


def test_a_config_without_an_engine_gets_pybullets_defaults():
    """The schema's engine is None so that Hydra can put either engine in; a config
    built without one runs on PyBullet, the reference engine."""
    run = RunConfig()
    assert run.engine == PybulletConfig()
    validate(run)
    assert RunConfig(engine=MujocoConfig()).engine == MujocoConfig()


def test_a_leg_loss_may_come_at_the_start_or_at_the_end_of_the_run():
    """[0, sim.duration] inclusive: t = 0 is the first control step, t = duration the
    last; 0.5 s is inside; just after the end is refused (it would never fire)."""
    for t in (0.0, 0.5, S.duration):
        validate(cfg({"leg_loss_events": [LegLossEvent(t, 3)]}))
    refused(
        cfg({"leg_loss_events": [LegLossEvent(1.0, 2), LegLossEvent(S.duration + EPS, 3)]}),
        "robot.leg_loss_events[1].t",
        S.duration + EPS,
        f"[0, sim.duration = {S.duration!r}] s (an event after the run never fires)",
    )
