"""Property: any config — each field drawn across and far beyond its range — is either
refused at the door naming a field of the config, or runs and ends in a documented
status. Never a traceback, never a hang (docs/reliability.md, "bad input").

The fields are found from the schemas themselves (`dataclasses.fields` of every group's
classes), so a field added later is drawn too. Most examples only validate (≈ 1 ms
each); the few valid ones that are cheap (≤ `RUN_STEPS` physics steps) are simulated,
at most `MAX_RUNS` per session, so the test stays well under a minute.
"""

from __future__ import annotations

import dataclasses
import math
import tempfile
import typing
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from centipede.config import (
    BaselineConfig,
    ConfigError,
    ControllerConfig,
    MujocoConfig,
    PybulletConfig,
    RobotConfig,
    RunConfig,
    SimConfig,
    validate,
)
from centipede.simulation import run
from terrains.config import BumpsConfig, GapsConfig, ScaffoldConfig, TerrainConfig

#: Statuses a run that was not refused may end with (centipede.simulation).
DOCUMENTED = ("ok", "diverged")
#: Most physics steps of a config that is simulated (settling + run: ≈ 1 s of wall time).
RUN_STEPS = 2500
MAX_RUNS = 6
_runs: list[str] = []

GROUPS = {
    "robot": [RobotConfig],
    "controller": [ControllerConfig, BaselineConfig],
    "terrain": [TerrainConfig, ScaffoldConfig, GapsConfig, BumpsConfig],
    "sim": [SimConfig],
    "engine": [PybulletConfig, MujocoConfig],
}
#: Factors applied to a default: across its range and far beyond, with sign changes.
FACTORS = [0.0, -1.0, 1e-9, 1e-3, 0.3, 0.9, 1.1, 3.0, 1e3, 1e12]
SPECIALS = [math.nan, math.inf, -math.inf, 0.0, -0.0, 1e308, -1e-300]


def _number(default: float) -> st.SearchStrategy[float]:
    scale = default if default else 1e-3
    return st.one_of(
        st.just(default),
        st.sampled_from(FACTORS).map(lambda f: f * scale),
        st.sampled_from(SPECIALS),
        st.floats(allow_nan=True, allow_infinity=True),
    )


def _integer(default: int) -> st.SearchStrategy[int]:
    return st.one_of(
        st.just(default),
        st.integers(-3, 3 * max(default, 2)),
        st.sampled_from([-(2**40), 2**31, 2**32, 10**9, 10**18]),
    )


def _value(hint: typing.Any, default: typing.Any) -> st.SearchStrategy[typing.Any]:
    """A strategy for one field, from its type hint and default."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if hint is bool:
        return st.booleans()
    if hint is int:
        return _integer(default)
    if hint is float:
        return _number(default)
    if hint is str:
        return st.one_of(
            st.just(default),
            st.sampled_from(["", "blocks", "steps", "rough", "newton", "cg", "elliptic", "x/../y"]),
        )
    if origin is typing.Union and type(None) in args:  # Optional[float]
        return st.one_of(st.none(), _number(0.5))
    if origin is list:
        return st.lists(_number(default[0] if default else 1e-3), max_size=4)
    if hint is typing.Any and isinstance(default, float):
        # a number or a list of them (`GapsConfig.width`: one width, or one per gap)
        return st.one_of(_number(default), st.lists(_number(default), max_size=4))
    raise AssertionError(f"no strategy for a field of type {hint!r}: add one")


@st.composite
def configs(draw: st.DrawFn) -> RunConfig:
    """A cheap base run (6 legs, 50 ms), then 1–3 fields of any group redrawn."""
    groups = {name: draw(st.sampled_from(classes))() for name, classes in GROUPS.items()}
    groups["robot"] = dataclasses.replace(groups["robot"], n_legs=6)
    groups["sim"] = dataclasses.replace(groups["sim"], duration=0.05)
    for _ in range(draw(st.integers(1, 3))):
        name = draw(st.sampled_from(sorted(groups)))
        obj = groups[name]
        hints = typing.get_type_hints(type(obj))
        f = draw(st.sampled_from([f.name for f in dataclasses.fields(obj)]))
        groups[name] = dataclasses.replace(obj, **{f: draw(_value(hints[f], getattr(obj, f)))})
    return RunConfig(**groups, seed=draw(_integer(0)))


def _assert_names_a_field(err: ConfigError) -> None:
    root = err.field_name.split(".")[0].split("[")[0]
    assert root in {"robot", "controller", "terrain", "sim", "seed", "engine"}, err
    assert err.field_name in str(err) and err.allowed


@settings(
    max_examples=400, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(configs())
def test_any_config_is_refused_naming_a_field_or_runs_to_a_documented_status(cfg):
    try:
        validate(cfg)
    except ConfigError as err:
        _assert_names_a_field(err)
        return
    s = cfg.sim
    if (s.settle_time + s.duration) / cfg.engine.physics_dt > RUN_STEPS or len(_runs) >= MAX_RUNS:
        return
    _runs.append(repr(cfg))
    with tempfile.TemporaryDirectory(prefix="property_run_") as out:
        try:
            summary = run(cfg, Path(out))
        except ConfigError as err:  # the engine's step check: refused, not crashed
            _assert_names_a_field(err)
            return
    assert summary["status"] in DOCUMENTED, summary
