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

import math
from dataclasses import replace
from pathlib import Path

import pytest

from centipede.config import (
    PYBULLET_MIN_CONTACT_DAMPING,
    ConfigError,
    ControllerConfig,
    MujocoConfig,
    PybulletConfig,
    RobotConfig,
    RunConfig,
    SimConfig,
    robot_mass,
    validate,
)
from terrains.config import BumpsConfig, PatchConfig, ProfileConfig, ScaffoldConfig, TerrainConfig

EPS = 1e-9
R, C, S = RobotConfig(), ControllerConfig(), SimConfig()
#: The default robot's weight (N): 2.2 g under 9.81 m/s².
WEIGHT = robot_mass(R) * S.gravity


def cfg(robot=None, controller=None, sim=None, terrain=None, engine=None, **top) -> RunConfig:
    return RunConfig(
        robot=replace(R, **(robot or {})),
        controller=controller if controller is not None else C,
        sim=replace(S, **(sim or {})),
        terrain=terrain if terrain is not None else TerrainConfig(),
        engine=engine if engine is not None else PybulletConfig(),
        **top,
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
    """weight / k < sim.max_penetration: the default robot (21.6 mN) on one foot sinks
    less than 0.3 mm for k above 72 N/m."""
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
    """0.5 N/m would sink the 21.6 mN robot by 43 mm: refused like any too soft patch."""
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
