"""Fixtures of the vcan suite: these tests need a Linux kernel with SocketCAN and a vcan0 bus.

This machine's kernel has none, so they run inside the QEMU guest of scripts/vcan-vm
(``make test-vcan``, part of ``make test``; see docs/vcan-harness.md). On an ordinary Linux box
with ``ip link add dev vcan0 type vcan && ip link set up vcan0`` they run directly:
``.venv/bin/python -m pytest tests/vcan``. Without vcan0 they FAIL (never skip).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

BRIDGE = Path(os.environ.get("HEXAPOD_CAN_BRIDGE", REPO / "target" / "release" / "can-bridge"))
FMU_DIR = Path(os.environ.get("HEXAPOD_FMU_DIR", REPO / "build" / "fmu"))
BUS = os.environ.get("HEXAPOD_VCAN", "vcan0")


def pytest_sessionstart(session):
    if not Path(f"/sys/class/net/{BUS}").exists():
        pytest.exit(
            f"no CAN interface {BUS}: run this suite where SocketCAN exists, e.g. `make test-vcan` "
            "(QEMU guest) or after `ip link add dev vcan0 type vcan && ip link set up vcan0`",
            returncode=1,
        )


def _require(path: Path, how: str) -> Path:
    if not path.is_file():
        pytest.fail(f"{path} is missing: {how}", pytrace=False)
    return path


@pytest.fixture(scope="session")
def bridge() -> Path:
    return _require(BRIDGE, "build it with `cargo build --release -p can-bridge` (make test does)")


@pytest.fixture(scope="session")
def real_fmus() -> dict[str, Path]:
    how = "build the FMUs with `cargo xtask fmus` (make test does)"
    return {
        "plant": _require(FMU_DIR / "HexapodPlant.fmu", how),
        "controller": _require(FMU_DIR / "HexapodController.fmu", how),
    }


@pytest.fixture(scope="session")
def mock_fmus() -> dict[str, Path]:
    from mocks import mock_paths

    try:
        return mock_paths()
    except FileNotFoundError as exc:
        pytest.fail(str(exc), pytrace=False)
