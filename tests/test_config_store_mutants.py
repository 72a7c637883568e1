"""`register_configs` seen from an empty ConfigStore (issue 15).

Hydra's ConfigStore is a process-wide singleton that the test session fills when it
first composes (or imports experiments.run), long before mutmut forks a mutant's
process: a mutated registration (a group or name misspelt, ``group=`` dropped, the wrong
schema) then only adds an entry next to the right one, and every in-process composition
still finds the right one. Here the store's repository is swapped for a copy holding only
Hydra's own entries, ``register_configs()`` fills it, and the test reads exactly what it
added; the original repository is put back afterwards whatever happens.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest
from conftest import CONF
from hydra import compose, initialize_config_dir
from hydra.core.config_store import ConfigStore
from hydra.errors import ConfigCompositionException
from omegaconf import OmegaConf

from centipede.config import (
    BaselineConfig,
    ControllerConfig,
    MujocoConfig,
    PybulletConfig,
    RobotConfig,
    RunConfig,
    SimConfig,
    register_configs,
)
from terrains.config import (
    BumpsConfig,
    GapsConfig,
    PatchConfig,
    ProfileConfig,
    ScaffoldConfig,
    TerrainConfig,
)

#: A ConfigStore entry's (group, file name); the group None at the top level.
Key = tuple[str | None, str]

#: (group, file name) → schema of every entry `register_configs` must add, and no other.
EXPECTED: dict[Key, type] = {
    (None, "run_schema.yaml"): RunConfig,
    ("schema/robot", "robot.yaml"): RobotConfig,
    ("schema/controller", "controller.yaml"): ControllerConfig,
    ("schema/controller", "baseline.yaml"): BaselineConfig,
    ("schema/terrain", "flat.yaml"): TerrainConfig,
    ("schema/terrain", "scaffold.yaml"): ScaffoldConfig,
    ("schema/terrain", "gaps.yaml"): GapsConfig,
    ("schema/terrain", "bumps.yaml"): BumpsConfig,
    ("schema/terrain", "patch.yaml"): PatchConfig,
    ("schema/terrain", "profile.yaml"): ProfileConfig,
    ("schema/sim", "sim.yaml"): SimConfig,
    ("schema/engine", "pybullet.yaml"): PybulletConfig,
    ("schema/engine", "mujoco.yaml"): MujocoConfig,
}


def _entries(repo: dict[str, Any], group: str | None = None) -> dict[Key, Any]:
    """{(group, file name): ConfigNode} of every leaf of a ConfigStore repository."""
    out: dict[Key, Any] = {}
    for key, value in repo.items():
        if isinstance(value, dict):
            out.update(_entries(value, key if group is None else f"{group}/{key}"))
        else:
            out[(group, key)] = value
    return out


@pytest.fixture
def fresh_store() -> Iterator[tuple[dict[Key, Any], dict[Key, Any]]]:
    """(Hydra's own entries, the store after ``register_configs()`` into a repository
    holding only them).

    Hydra's subtree is shared, not copied: Hydra's plugins register their configs into
    it once per process, when first composing, and must stay there for later tests.
    """
    store = ConfigStore.instance()
    saved = store.repo
    store.repo = {k: v for k, v in saved.items() if k == "hydra" or k.startswith("_dummy")}
    try:
        hydra_entries = _entries(store.repo)
        register_configs()
        yield hydra_entries, _entries(store.repo)
    finally:
        store.repo = saved


def test_register_configs_adds_exactly_the_schemas(fresh_store):
    """Every schema under its group and name, each of its own dataclass type, and
    nothing else added or replaced (Hydra's own entries are the same objects)."""
    hydra_entries, after = fresh_store
    added = {k: v for k, v in after.items() if k not in hydra_entries}
    assert set(added) == set(EXPECTED)
    for key, schema in EXPECTED.items():
        node = added[key]
        assert (node.group, node.name, node.package) == (key[0], key[1], None), key
        assert OmegaConf.get_type(node.node) is schema, key
    assert all(after[k] is hydra_entries[k] for k in hydra_entries)


#: Each option of each group in centipede/conf/ and the schema its composed node must have.
OPTIONS = [
    ("robot=default", "robot", RobotConfig),
    ("controller=reflex", "controller", ControllerConfig),
    ("controller=baseline", "controller", BaselineConfig),
    ("terrain=flat", "terrain", TerrainConfig),
    ("terrain=disappearing_scaffold", "terrain", ScaffoldConfig),
    ("terrain=gaps", "terrain", GapsConfig),
    ("terrain=rough", "terrain", BumpsConfig),
    ("terrain=slippery", "terrain", PatchConfig),
    ("terrain=profile", "terrain", ProfileConfig),
    ("sim=default", "sim", SimConfig),
    ("engine=pybullet", "engine", PybulletConfig),
    ("engine=mujoco", "engine", MujocoConfig),
]


@pytest.mark.parametrize(("override", "key", "schema"), OPTIONS)
def test_conf_composes_against_the_freshly_registered_schemas(fresh_store, override, key, schema):
    """conf/'s yaml files name their schema as ``/schema/<group>/<name>``: composed
    from the store ``register_configs`` filled, the node has that schema's type (a
    registration under another group or name fails to compose), and the whole config
    is a RunConfig."""
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF)):
        cfg = compose("config", overrides=[override])
    assert OmegaConf.get_type(cfg) is RunConfig
    assert OmegaConf.get_type(cfg[key]) is schema


def test_a_misspelt_key_is_refused_by_the_fresh_schema(fresh_store):
    """The schema is what makes a typo an error: ``terrain.widht`` is not a field of
    GapsConfig, and a gap count that is not a number is not an int."""
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF)):
        with pytest.raises(ConfigCompositionException, match="widht"):
            compose("config", overrides=["terrain=gaps", "terrain.widht=0.004"])
        with pytest.raises(ConfigCompositionException, match="count"):
            compose("config", overrides=["terrain=gaps", "terrain.count=two"])
