"""The cluster fixture's port search: a block with any port taken is skipped."""

from __future__ import annotations

import socket

from cluster.conftest import _free_ports


def test_a_block_with_a_port_in_use_is_skipped():
    base = _free_ports(26817)
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as busy:
        busy.bind(("127.0.0.1", base + 3))  # the last of the four (MariaDB's)
        busy.listen()
        moved = _free_ports(base)
    assert moved >= base + 10 and (moved - base) % 10 == 0
    assert _free_ports(base) == base  # free again once released
