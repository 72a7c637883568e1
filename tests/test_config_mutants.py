"""Every range check of `centipede.config.validate` and `terrains.scenarios` on both
sides of its boundary (issue 15): the value just outside is refused naming the field,
the value at (or just inside) the boundary passes. A check dropped, a comparison turned
(< for ≤) or the wrong field named fails here.

Built from the dataclass defaults (no Hydra composition), so each case costs
microseconds. EPS = 1e-9 of the quantity's unit is far below every physical scale here
and far above the rounding of the comparisons.
"""

import math
from dataclasses import replace

import pytest

from centipede.config import (
    MAX_SOLVER_ITERATIONS,
    SUPPORTED_LEGS,
    BaselineConfig,
    ConfigError,
    ControllerConfig,
    PybulletConfig,
    RobotConfig,
    RunConfig,
    SimConfig,
    max_legs,
    validate,
)
from terrains.config import BumpsConfig, GapsConfig, ScaffoldConfig, TerrainConfig
from terrains.model import GroundPiece, Terrain
from terrains.scenarios import MAX_PIECES, MIN_PIECE_LENGTH, check_layout, validate_terrain

EPS = 1e-9
R, C, S, E = RobotConfig(), ControllerConfig(), SimConfig(), PybulletConfig()
MIN_LEGS = SUPPORTED_LEGS["pybullet"][0]  # 5: the smallest robot PyBullet runs
BODY = R.n_legs * (R.t_to_c + R.c_to_t)  # 0.08 m
REACH = C.l_bar * math.sin(R.hip_angle_limit)  # the stroke a leg can reach (m)


def cfg(robot=None, controller=None, sim=None, terrain=None, engine=None, **top) -> RunConfig:
    return RunConfig(
        robot=replace(R, **(robot or {})),
        controller=controller if controller is not None else C,
        sim=replace(S, **(sim or {})),
        terrain=terrain if terrain is not None else TerrainConfig(),
        engine=replace(E, **(engine or {})),
        **top,
    )


def _reported(run: RunConfig, field: str, allowed: str):
    """The value the refusal must report: the field's own, except the stroke check,
    which reports the larger stroke limit."""
    if allowed.startswith("< l_bar·sin"):
        return max(run.controller.x_aep, run.controller.x_pep)
    value = run
    for part in field.split("."):
        value = getattr(value, part)
    return value


def refused(run: RunConfig, field: str, allowed: str) -> None:
    with pytest.raises(ConfigError) as err:
        validate(run)
    assert err.value.field_name == field
    assert err.value.allowed.startswith(allowed)
    assert f": {field} = " in str(err.value)
    expect = _reported(run, field, allowed)
    assert err.value.value == expect or (math.isnan(expect) and math.isnan(err.value.value))


def ctrl(**kw):
    return replace(C, **kw)


# (bad config, field, text of the allowed range, good config at the boundary)
CASES = {
    "n_legs low": (
        cfg({"n_legs": MIN_LEGS - 1}),
        "robot.n_legs",
        f"{MIN_LEGS} ≤ n_legs",
        cfg({"n_legs": MIN_LEGS}),
    ),
    "n_legs high": (
        cfg({"n_legs": max_legs() + 1}),
        "robot.n_legs",
        f"{MIN_LEGS} ≤ n_legs ≤ {max_legs()} on engine=pybullet",
        cfg({"n_legs": max_legs()}, terrain=TerrainConfig(x_start=-0.5)),
    ),
    **{
        f"{n} zero": (
            cfg({n: 0.0}),
            f"robot.{n}",
            "a finite number > 0",
            cfg({n: getattr(R, n) * (1 + 1e-6)}),
        )
        for n in (
            "t_to_c",
            "c_to_t",
            "mass_c",
            "mass_t",
            "mass_foot",
            "body_radius",
            "foot_radius",
            "leg_stiffness",
            "hip_stiffness",
            "body_stiffness",
        )
    },
    "mass_c nan": (cfg({"mass_c": math.nan}), "robot.mass_c", "a finite number", cfg()),
    "mass_c inf": (cfg({"mass_c": math.inf}), "robot.mass_c", "a finite number", cfg()),
    "leg_length_min zero": (
        cfg({"leg_length_min": 0.0}),
        "robot.leg_length_min",
        "a finite number > 0",
        cfg({"leg_length_min": R.foot_radius + EPS}),
    ),
    "hip_angle_limit zero": (
        cfg({"hip_angle_limit": 0.0}),
        "robot.hip_angle_limit",
        "a finite number > 0",
        cfg(),
    ),
    **{
        f"{n} negative": (cfg({n: -EPS}), f"robot.{n}", "a finite number >= 0", cfg({n: 0.0}))
        for n in ("leg_damping", "hip_damping", "body_damping", "foot_friction", "body_friction")
    },
    "body_damping inf": (
        cfg({"body_damping": math.inf}),
        "robot.body_damping",
        "a finite number",
        cfg(),
    ),
    "hip_angle_limit pi/2": (
        cfg({"hip_angle_limit": math.pi / 2}),
        "robot.hip_angle_limit",
        "(0, π/2)",
        cfg({"hip_angle_limit": math.pi / 2 - 1e-6}),
    ),
    "leg_length_max = min": (
        cfg({"leg_length_max": R.leg_length_min}),
        "robot.leg_length_max",
        "> robot.leg_length_min",
        cfg(),
    ),
    "foot_radius = leg_length_min": (
        cfg({"foot_radius": R.leg_length_min}),
        "robot.foot_radius",
        "< robot.leg_length_min",
        cfg({"foot_radius": R.leg_length_min - EPS}),
    ),
    # controller
    **{
        f"{n} zero": (
            cfg(controller=ctrl(**{n: 0.0})),
            f"controller.{n}",
            "a finite number > 0",
            cfg(),
        )
        for n in ("v_stance", "v_swing", "v_landing", "n_contact", "cos_phi_min")
    },
    "x_aep zero": (
        cfg(controller=ctrl(x_aep=0.0)),
        "controller.x_aep",
        "a finite number > 0",
        cfg(controller=ctrl(x_aep=C.x_wait + EPS, x_get=0.0)),
    ),
    "x_pep zero": (
        cfg(controller=ctrl(x_pep=0.0, x_wait=1e-3, x_lost=1e-3)),
        "controller.x_pep",
        "a finite number > 0",
        cfg(),
    ),
    "l_bar zero": (
        cfg(controller=ctrl(l_bar=0.0)),
        "controller.l_bar",
        "a finite number > 0",
        cfg(),
    ),
    "beta negative": (
        cfg(controller=ctrl(beta=-EPS)),
        "controller.beta",
        "a finite number >= 0",
        cfg(controller=ctrl(beta=0.0)),
    ),
    "x_wait at -x_pep": (
        cfg(controller=ctrl(x_wait=-C.x_pep)),
        "controller.x_wait",
        "(−x_pep, x_aep)",
        cfg(controller=ctrl(x_wait=-C.x_pep + EPS)),
    ),
    "x_wait at x_aep": (
        cfg(controller=ctrl(x_wait=C.x_aep)),
        "controller.x_wait",
        "(−x_pep, x_aep)",
        cfg(controller=ctrl(x_wait=C.x_aep - EPS)),
    ),
    "x_lost at -x_pep": (
        cfg(controller=ctrl(x_lost=-C.x_pep)),
        "controller.x_lost",
        "> −x_pep",
        cfg(controller=ctrl(x_lost=-C.x_pep + EPS)),
    ),
    "x_lost beyond x_aep": (
        cfg(controller=ctrl(x_lost=C.x_aep + EPS)),
        "controller.x_lost",
        "> −x_pep",
        cfg(controller=ctrl(x_lost=C.x_aep)),
    ),
    "x_get at x_aep": (
        cfg(controller=ctrl(x_get=C.x_aep)),
        "controller.x_get",
        "< x_aep",
        cfg(controller=ctrl(x_get=C.x_aep - EPS)),
    ),
    "x_get beyond -x_pep": (
        cfg(controller=ctrl(x_get=-C.x_pep - EPS)),
        "controller.x_get",
        "< x_aep",
        cfg(controller=ctrl(x_get=-C.x_pep)),
    ),
    "cos_phi_min one": (
        cfg(controller=ctrl(cos_phi_min=1.0)),
        "controller.cos_phi_min",
        "(0, 1)",
        cfg(controller=ctrl(cos_phi_min=1.0 - EPS)),
    ),
    "l_bar at leg_length_max": (
        cfg(controller=ctrl(l_bar=R.leg_length_max, beta=0.0)),
        "controller.l_bar",
        "(robot.leg_length_min, robot.leg_length_max)",
        cfg(controller=ctrl(l_bar=R.leg_length_max - EPS, beta=0.0)),
    ),
    "l_bar at leg_length_min": (
        cfg(
            {"hip_angle_limit": 1.5},
            controller=ctrl(l_bar=R.leg_length_min, x_aep=3e-3, x_pep=3e-3),
        ),
        "controller.l_bar",
        "(robot.leg_length_min",
        # just inside, the legs must not sag by more than EPS either (the load check):
        # stiff enough legs
        cfg(
            {"hip_angle_limit": 1.5, "leg_stiffness": 1e9},
            controller=ctrl(l_bar=R.leg_length_min + EPS, x_aep=3e-3, x_pep=3e-3),
        ),
    ),
    "beta above the leg": (
        cfg(controller=ctrl(beta=R.leg_length_max - C.l_bar)),
        "controller.beta",
        f"< robot.leg_length_max − l_bar = {R.leg_length_max - C.l_bar!r}",
        cfg(controller=ctrl(beta=R.leg_length_max - C.l_bar - EPS)),
    ),
    "x_aep beyond reach": (
        cfg(controller=ctrl(x_aep=REACH)),
        "controller.x_aep",
        f"< l_bar·sin(robot.hip_angle_limit) = {REACH!r}",
        cfg(controller=ctrl(x_aep=REACH - EPS)),
    ),
    "x_pep beyond reach": (
        cfg(controller=ctrl(x_pep=REACH)),
        "controller.x_pep",
        "< l_bar·sin(robot.hip_angle_limit)",
        cfg(controller=ctrl(x_pep=REACH - EPS)),
    ),
    # the predetermined gait
    "period zero": (
        cfg(controller=BaselineConfig(period=0.0)),
        "controller.period",
        "a finite number > 0",
        cfg(controller=BaselineConfig()),
    ),
    "duty 0": (
        cfg(controller=BaselineConfig(duty_factor=0.0)),
        "controller.duty_factor",
        "(0, 1)",
        cfg(controller=BaselineConfig(duty_factor=EPS)),
    ),
    "duty 1": (
        cfg(controller=BaselineConfig(duty_factor=1.0)),
        "controller.duty_factor",
        "(0, 1)",
        cfg(controller=BaselineConfig(duty_factor=1.0 - EPS)),
    ),
    "lag negative": (
        cfg(controller=BaselineConfig(phase_lag=-EPS)),
        "controller.phase_lag",
        "[0, 1)",
        cfg(controller=BaselineConfig(phase_lag=0.0)),
    ),
    "lag 1": (
        cfg(controller=BaselineConfig(phase_lag=1.0)),
        "controller.phase_lag",
        "[0, 1)",
        cfg(controller=BaselineConfig(phase_lag=1.0 - EPS)),
    ),
    # sim
    **{
        f"{n} zero": (cfg(sim={n: 0.0}), f"sim.{n}", "a finite number > 0", cfg())
        for n in (
            "duration",
            "gravity",
            "max_linear_joint_velocity",
            "max_angular_joint_velocity",
            "max_penetration",
        )
    },
    "control_dt zero": (
        cfg(sim={"control_dt": 0.0}),
        "sim.control_dt",
        "a finite number > 0",
        cfg(),
    ),
    "record_dt zero": (cfg(sim={"record_dt": 0.0}), "sim.record_dt", "a finite number > 0", cfg()),
    "clearance negative": (
        cfg(sim={"initial_clearance": -EPS}),
        "sim.initial_clearance",
        "a finite number >= 0",
        cfg(sim={"initial_clearance": 0.0}),
    ),
    "settle negative": (
        cfg(sim={"settle_time": -EPS}),
        "sim.settle_time",
        "a finite number >= 0",
        cfg(sim={"settle_time": 0.0}),
    ),
    # the engine's own settings (engine=pybullet)
    **{
        f"{n} zero": (cfg(engine={n: 0.0}), f"engine.{n}", "a finite number > 0", cfg())
        for n in ("physics_dt", "contact_breaking_threshold")
    },
    "solver_iterations": (
        cfg(engine={"solver_iterations": 0}),
        "engine.solver_iterations",
        f"an integer in [1, {MAX_SOLVER_ITERATIONS}]",
        cfg(engine={"solver_iterations": 1}),
    ),
    "solver_iterations high": (
        cfg(engine={"solver_iterations": MAX_SOLVER_ITERATIONS + 1}),
        "engine.solver_iterations",
        f"an integer in [1, {MAX_SOLVER_ITERATIONS}]",
        cfg(engine={"solver_iterations": MAX_SOLVER_ITERATIONS}),
    ),
    "control_dt fraction": (
        cfg(sim={"control_dt": 3e-4}),
        "sim.control_dt",
        "a whole multiple",
        cfg(sim={"control_dt": 4e-4}),
    ),
    "control_dt below": (
        cfg(sim={"control_dt": 1e-4}),
        "sim.control_dt",
        "a whole multiple",
        cfg(sim={"control_dt": 2e-4}),
    ),
    "record_dt fraction": (
        cfg(sim={"record_dt": 1.01e-2}),
        "sim.record_dt",
        "a whole multiple of sim.control_dt",
        cfg(sim={"record_dt": 1.1e-2}),
    ),
    # 51 physics steps but 10.2 control steps: the record step counts control steps
    "record_dt of physics steps": (
        cfg(sim={"record_dt": 1.02e-2}),
        "sim.record_dt",
        "a whole multiple of sim.control_dt",
        cfg(sim={"record_dt": 1.1e-2}),
    ),
    "duration below record_dt": (
        cfg(sim={"duration": S.record_dt - EPS}),
        "sim.duration",
        "≥ sim.record_dt",
        cfg(sim={"duration": S.record_dt}),
    ),
    "x_start at the tail": (
        cfg(terrain=TerrainConfig(x_start=-BODY)),
        "terrain.x_start",
        f"< −(body length) = {-BODY!r} (",
        cfg(terrain=TerrainConfig(x_start=-BODY - EPS)),
    ),
    "seed negative": (cfg(seed=-1), "seed", "an integer in [0, 2**32)", cfg(seed=0)),
    "seed 2**32": (cfg(seed=2**32), "seed", "an integer in [0, 2**32)", cfg(seed=2**32 - 1)),
}


@pytest.mark.parametrize("bad, field, allowed, good", CASES.values(), ids=CASES.keys())
def test_validate_refuses_just_outside_and_accepts_the_boundary(bad, field, allowed, good):
    refused(bad, field, allowed)
    validate(good)


D = 20.0  # sim.duration (s) the terrain checks are given
MAX_COUNT = MAX_PIECES // 2  # most gaps or blocks (bounded work: each is an engine body)
# The accepted side of a boundary that leaves a ground piece (the removed stretch, a gap,
# a block, the ground before or after) leaves it MIN_PIECE_LENGTH + EPS long: a shorter
# piece is refused by the layout check.
SCAFFOLD, GAPS, BUMPS = ScaffoldConfig(), GapsConfig(), BumpsConfig()
TIMED = replace(SCAFFOLD, remove_when_head_at=None, remove_at_time=1.0)
ROUGH = replace(BUMPS, kind="rough", height_min=0.0)

TERRAIN_CASES = {
    "x_end at x_start": (
        TerrainConfig(x_end=-0.2),
        "x_end",
        "> terrain.x_start = -0.2",
        TerrainConfig(x_end=-0.2 + 0.1),
    ),
    "thickness zero": (
        TerrainConfig(thickness=0.0),
        "thickness",
        "> 0",
        TerrainConfig(thickness=EPS),
    ),
    "scaffold width zero": (
        replace(SCAFFOLD, width=0.0),
        "width",
        "> 0",
        replace(SCAFFOLD, width=MIN_PIECE_LENGTH + EPS),
    ),
    "scaffold start at x_start": (
        replace(SCAFFOLD, start=SCAFFOLD.x_start),
        "start",
        "> terrain.x_start",
        replace(SCAFFOLD, start=SCAFFOLD.x_start + MIN_PIECE_LENGTH + EPS),
    ),
    "scaffold reaches x_end": (
        replace(SCAFFOLD, width=SCAFFOLD.x_end - SCAFFOLD.start),
        "width",
        f"< terrain.x_end − terrain.start = {SCAFFOLD.x_end - SCAFFOLD.start!r} (",
        replace(SCAFFOLD, width=SCAFFOLD.x_end - SCAFFOLD.start - MIN_PIECE_LENGTH - EPS),
    ),
    "scaffold depth below thickness": (
        replace(SCAFFOLD, depth=SCAFFOLD.thickness - EPS),
        "depth",
        "≥ terrain.thickness",
        replace(SCAFFOLD, depth=SCAFFOLD.thickness),
    ),
    "no trigger": (
        replace(SCAFFOLD, remove_when_head_at=None),
        "remove_at_time",
        "exactly one of",
        SCAFFOLD,
    ),
    "two triggers": (
        replace(SCAFFOLD, remove_at_time=1.0),
        "remove_at_time",
        "exactly one of",
        TIMED,
    ),
    "removal before 0": (
        replace(TIMED, remove_at_time=-EPS),
        "remove_at_time",
        "[0, sim.duration",
        replace(TIMED, remove_at_time=0.0),
    ),
    "removal after the run": (
        replace(TIMED, remove_at_time=D + EPS),
        "remove_at_time",
        f"[0, sim.duration = {D!r}] s",
        replace(TIMED, remove_at_time=D),
    ),
    "head trigger at 0": (
        replace(SCAFFOLD, remove_when_head_at=0.0),
        "remove_when_head_at",
        "(0, terrain.x_end",
        replace(SCAFFOLD, remove_when_head_at=EPS),
    ),
    "head trigger at x_end": (
        replace(SCAFFOLD, remove_when_head_at=SCAFFOLD.x_end),
        "remove_when_head_at",
        f"(0, terrain.x_end = {SCAFFOLD.x_end!r}) m",
        replace(SCAFFOLD, remove_when_head_at=SCAFFOLD.x_end - EPS),
    ),
    "max_rise negative": (
        replace(SCAFFOLD, restore_max_rise=-EPS),
        "restore_max_rise",
        "≥ 0",
        replace(SCAFFOLD, restore_max_rise=0.0),
    ),
    "press negative": (
        replace(SCAFFOLD, restore_press=-EPS, restore_max_press=0.0),
        "restore_press",
        "≥ 0",
        replace(SCAFFOLD, restore_press=0.0, restore_max_press=0.0),
    ),
    "max_press below press": (
        replace(SCAFFOLD, restore_max_press=SCAFFOLD.restore_press - EPS),
        "restore_max_press",
        f"≥ terrain.restore_press = {SCAFFOLD.restore_press!r}",
        replace(SCAFFOLD, restore_max_press=SCAFFOLD.restore_press),
    ),
    "restore delay zero": (
        replace(SCAFFOLD, restore_delay=0.0),
        "restore_delay",
        "(0, sim.duration − removal time",
        replace(SCAFFOLD, restore_delay=EPS),
    ),
    "restore after the run": (
        replace(TIMED, restore_delay=D - 1.0 + 1e-6),
        "restore_delay",
        f"(0, sim.duration − removal time = {D - 1.0!r}] s",
        replace(TIMED, restore_delay=D - 1.0),
    ),
    "restore on a head trigger": (
        replace(SCAFFOLD, restore_delay=D + 1e-6),
        "restore_delay",
        f"(0, sim.duration − removal time = {D!r}] s",
        replace(SCAFFOLD, restore_delay=D),
    ),
    "gap count zero": (
        replace(GAPS, count=0),
        "count",
        f"an integer in [1, {MAX_COUNT}]",
        replace(GAPS, count=1),
    ),
    "gap count high": (
        replace(GAPS, count=MAX_COUNT + 1, x_end=30.0),
        "count",
        f"an integer in [1, {MAX_COUNT}]",
        replace(GAPS, count=MAX_COUNT, x_end=30.0),
    ),
    "gap widths": (
        replace(GAPS, count=3, width=[0.004, 0.006]),
        "width",
        "one width (e.g. terrain.width=0.012), or a list of terrain.count = 3 widths",
        replace(GAPS, count=3, width=[0.004]),
    ),
    "gap width zero": (
        replace(GAPS, width=0.0),
        "width",
        "> 0",
        replace(GAPS, width=MIN_PIECE_LENGTH + EPS),
    ),
    "gap width[1] zero": (
        replace(GAPS, count=2, width=[0.004, 0.0]),
        "width[1]",
        "> 0",
        replace(GAPS, count=2, width=[0.004, MIN_PIECE_LENGTH + EPS]),
    ),
    "gap spacing zero": (
        replace(GAPS, count=2, spacing=0.0),
        "spacing",
        "> 0",
        replace(GAPS, count=1, spacing=0.0),
    ),
    "gap depth": (
        replace(GAPS, depth=GAPS.thickness - EPS),
        "depth",
        "≥ terrain.thickness",
        replace(GAPS, depth=GAPS.thickness),
    ),
    "first gap at x_start": (
        replace(GAPS, start=GAPS.x_start),
        "start",
        "> terrain.x_start",
        replace(GAPS, start=GAPS.x_start + MIN_PIECE_LENGTH + EPS),
    ),
    "last gap at x_end": (
        replace(GAPS, start=GAPS.x_end - GAPS.width),
        "x_end",
        "> the end of the last gap",
        replace(GAPS, start=GAPS.x_end - GAPS.width - MIN_PIECE_LENGTH - EPS),
    ),
    "bump kind": (
        replace(BUMPS, kind="waves"),
        "kind",
        "'blocks', 'steps' or 'rough'",
        replace(BUMPS, kind="steps"),
    ),
    "bump count": (
        replace(BUMPS, count=0),
        "count",
        f"an integer in [1, {MAX_COUNT}]",
        replace(BUMPS, count=1),
    ),
    "bump count high": (
        replace(BUMPS, count=MAX_COUNT + 1, x_end=30.0),
        "count",
        f"an integer in [1, {MAX_COUNT}]",
        replace(BUMPS, count=MAX_COUNT, x_end=30.0),
    ),
    "bump height": (replace(BUMPS, height=0.0), "height", "> 0", replace(BUMPS, height=EPS)),
    "bump length": (
        replace(BUMPS, length=0.0),
        "length",
        "> 0",
        replace(BUMPS, length=MIN_PIECE_LENGTH + EPS),
    ),
    "rough height_min negative": (
        replace(ROUGH, height_min=-EPS),
        "height_min",
        "[0, terrain.height",
        ROUGH,
    ),
    "rough height_min above": (
        replace(ROUGH, height_min=ROUGH.height + EPS),
        "height_min",
        "[0, terrain.height",
        replace(ROUGH, height_min=ROUGH.height),
    ),
    "block spacing": (
        replace(BUMPS, spacing=0.0),
        "spacing",
        "> 0",
        replace(BUMPS, kind="steps", spacing=0.0),
    ),
    "first block at x_start": (
        replace(BUMPS, start=BUMPS.x_start),
        "start",
        "> terrain.x_start",
        replace(BUMPS, start=BUMPS.x_start + MIN_PIECE_LENGTH + EPS),
    ),
    "last block at x_end": (
        replace(BUMPS, count=1, start=BUMPS.x_end - BUMPS.length),
        "x_end",
        "> the end of the last block",
        replace(BUMPS, count=1, start=BUMPS.x_end - BUMPS.length - MIN_PIECE_LENGTH - EPS),
    ),
}


@pytest.mark.parametrize(
    "bad, field, allowed, good", TERRAIN_CASES.values(), ids=TERRAIN_CASES.keys()
)
def test_terrain_checks_refuse_just_outside_and_accept_the_boundary(bad, field, allowed, good):
    with pytest.raises(ConfigError) as err:
        validate_terrain(bad, D)
    assert err.value.field_name == f"terrain.{field}"
    assert err.value.allowed.startswith(allowed)
    name, _, index = field.partition("[")
    value = getattr(bad, name)
    assert err.value.value == (value[int(index[:-1])] if index else value)
    validate_terrain(good, D)


def test_layout_check_refuses_empty_pieces_and_touching_is_not_overlapping():
    with pytest.raises(ConfigError, match="<piece a>"):
        check_layout(Terrain((GroundPiece("a", 0.1, 0.1, 0.0, 0.01),)))
    abutting = Terrain(
        (GroundPiece("a", 0.0, 0.1, 0.0, 0.01), GroundPiece("b", 0.1, 0.2, 0.0, 0.01))
    )
    check_layout(abutting)  # sharing an edge is not overlapping
    touching_z = Terrain(
        (GroundPiece("a", 0.0, 0.1, 0.0, 0.01), GroundPiece("b", 0.05, 0.2, -0.01, 0.01))
    )
    check_layout(touching_z)  # b's top is a's bottom
    for lower in (-0.01 + EPS, 0.0):
        with pytest.raises(ConfigError, match="<pieces a, b>"):
            check_layout(
                Terrain(
                    (
                        GroundPiece("a", 0.0, 0.1, 0.0, 0.01),
                        GroundPiece("b", 0.05, 0.2, lower, 0.01),
                    )
                )
            )
