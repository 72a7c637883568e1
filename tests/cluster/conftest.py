"""A one-node SLURM cluster on localhost for the tests marked ``slurm``
(`scripts/local_slurm.sh`), started once per test process and stopped after it.

Where the daemons are not installed (a developer machine without SLURM), every test
that asks for the cluster is skipped, saying what to install; `.ci/run` installs them.
Where they are installed but the cluster does not come up, the tests fail: that is a
broken setup, not a missing one.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "scripts" / "local_slurm.sh"
#: What the script runs: the daemons, the database behind accounting, the clients.
TOOLS = (
    "slurmctld",
    "slurmd",
    "slurmdbd",
    "munged",
    "mariadbd",
    "mariadb-install-db",
    "sbatch",
    "squeue",
    "scancel",
    "sacct",
    "sacctmgr",
    "sinfo",
)
#: The partition the script configures.
PARTITION = "debug"


@dataclass(frozen=True)
class Cluster:
    """A running local cluster: its directory and the environment that reaches it."""

    dir: Path
    env: dict[str, str]

    def command(self, *args: str) -> str:
        """Run a SLURM client command against this cluster; its stdout."""
        return subprocess.run(
            args, env=self.env, check=True, capture_output=True, text=True, timeout=30
        ).stdout


def _free_ports(first: int, count: int = 4, tries: int = 100) -> int:
    """The lowest base ≥ ``first`` (in steps of 10) whose ``count`` consecutive ports
    on 127.0.0.1 can all be bound now. A fixed base made a second test run on the same
    machine, or the daemons of an aborted one still holding their ports, fail to start
    with a bind error in a daemon's log; a busy block is now skipped instead. (Another
    process can still take a port between this check and the daemon's bind: the start
    then fails, naming the log.)"""
    for base in range(first, first + 10 * tries, 10):
        probes = [socket.socket(socket.AF_INET, socket.SOCK_STREAM) for _ in range(count)]
        try:
            for offset, probe in enumerate(probes):
                probe.bind(("127.0.0.1", base + offset))
            return base
        except OSError:
            continue
        finally:
            for probe in probes:
                probe.close()
    raise RuntimeError(f"no {count} free consecutive ports in [{first}, {first + 10 * tries})")


def _missing_tools() -> list[str]:
    path = os.environ.get("PATH", "") + os.pathsep + "/usr/sbin" + os.pathsep + "/sbin"
    return [t for t in TOOLS if shutil.which(t, path=path) is None]


@pytest.fixture(scope="session")
def slurm_cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Cluster]:
    missing = _missing_tools()
    if missing:
        pytest.skip(
            f"SLURM is not installed here (missing: {', '.join(missing)}); "
            "Debian: apt-get install slurm-wlm slurmdbd munge mariadb-server"
        )
    # One cluster per pytest-xdist worker, each on its own ports (slurmctld, slurmd,
    # slurmdbd, MariaDB: four consecutive ones), searched from a block of its own so
    # that two workers never probe the same ports.
    worker = os.environ.get("PYTEST_XDIST_WORKER", "gw0")
    port = _free_ports(16817 + 1000 * int(worker.removeprefix("gw") or 0))
    cluster_dir = tmp_path_factory.mktemp("slurm")
    env = dict(os.environ, LOCAL_SLURM_PORT=str(port))
    started = subprocess.run(
        [str(SCRIPT), "start", str(cluster_dir)],
        env=env,
        check=False,
        capture_output=True,
        text=True,
        timeout=180,
    )
    if started.returncode != 0:
        pytest.fail(f"the local SLURM cluster did not start:\n{started.stderr}")
    # PYTHONPATH: the jobs import this checkout's code whatever their working directory.
    cluster = Cluster(
        cluster_dir,
        dict(
            os.environ,
            SLURM_CONF=str(cluster_dir / "slurm.conf"),
            PYTHONHASHSEED="0",
            PYTHONPATH=str(REPO),
        ),
    )
    try:
        yield cluster
    finally:
        subprocess.run(
            [str(SCRIPT), "stop", str(cluster_dir)],
            env=env,
            timeout=60,
            check=True,
            capture_output=True,
        )
