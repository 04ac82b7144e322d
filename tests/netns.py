"""A private network namespace for the tests on python-can's udp_multicast bus (``unshare --net``,
as root): loopback up and a multicast route, so nothing is sent onto a real network."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BRIDGE = REPO / "target" / "release" / "can-bridge"


def require_bridge_and_unshare() -> Path:
    """The release bridge, or the test fails saying how to get it (and unshare)."""
    if not BRIDGE.is_file():
        pytest.fail(f"{BRIDGE} is missing: `cargo build --release -p can-bridge` (make test does)", pytrace=False)
    if shutil.which("unshare") is None:
        pytest.fail("unshare (util-linux) is needed for a private network namespace", pytrace=False)
    return BRIDGE


def quote(args) -> str:
    """A command line for ``sh`` (single-quoted arguments)."""
    return " ".join(f"'{a}'" for a in args)


def run_in_netns(script: str, timeout: float) -> subprocess.CompletedProcess:
    """``script`` (sh) in a fresh network namespace with a multicast route on loopback."""
    setup = "ip link set lo up && ip route add 224.0.0.0/4 dev lo || exit 1; "
    return subprocess.run(
        ["unshare", "--net", "sh", "-c", setup + script], capture_output=True, text=True, timeout=timeout
    )
