"""Shared fixtures of the Python test suite.

``plant_fmu`` / ``controller_fmu`` are the FMUs the packaging command writes to ``build/fmu/``.
A test that needs them FAILS (never skips) when they are missing: a green suite must mean that the
FMUs were tested. ``mock_pair`` is the two mock FMUs with the hexapod's variable names (tests/mocks.py, built
by ``cargo xtask mocks``) for testing the master itself without the real plant and controller.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
#: where the FMUs are looked for; HEXAPOD_FMU_DIR overrides build/fmu (e.g. for a CI artefact)
FMU_DIR = Path(os.environ.get("HEXAPOD_FMU_DIR", REPO / "build" / "fmu"))
PLANT_FMU = FMU_DIR / "HexapodPlant.fmu"
CONTROLLER_FMU = FMU_DIR / "HexapodController.fmu"

sys.path.insert(0, str(Path(__file__).resolve().parent))


def _require(path: Path) -> Path:
    if not path.is_file():
        pytest.fail(
            f"{path} is missing: build the FMUs first with the packaging command `cargo xtask fmus` (or `make fmus`)",
            pytrace=False,
        )
    return path


@pytest.fixture(scope="session")
def plant_fmu() -> Path:
    """Path of build/fmu/HexapodPlant.fmu (fails the test if missing)."""
    return _require(PLANT_FMU)


@pytest.fixture(scope="session")
def controller_fmu() -> Path:
    """Path of build/fmu/HexapodController.fmu (fails the test if missing)."""
    return _require(CONTROLLER_FMU)


@pytest.fixture(scope="session")
def fmus(plant_fmu, controller_fmu) -> dict[str, Path]:
    """The role -> path mapping the master takes."""
    return {"plant": plant_fmu, "controller": controller_fmu}


@pytest.fixture(scope="session")
def mock_pair() -> dict[str, Path]:
    """Mock plant and controller FMUs (crate fmu-mocks) with the hexapod's variable names."""
    from mocks import mock_paths

    try:
        return mock_paths()
    except FileNotFoundError as exc:
        pytest.fail(str(exc), pytrace=False)


def pytest_terminal_summary(terminalreporter):
    """Say once, at the end, why the FMU tests failed when the FMUs are missing."""
    missing = [p for p in (PLANT_FMU, CONTROLLER_FMU) if not p.is_file()]
    if missing:
        terminalreporter.write_line(
            "FMUs missing: "
            + ", ".join(str(p) for p in missing)
            + " -- run `cargo xtask fmus` (or `make fmus`), then rerun the tests.",
            red=True,
        )


@pytest.fixture(scope="session")
def engine_ensembles(fmus):
    """engine name -> its cross-validation ensemble (``crossval.plant_ensemble``), each run
    once per session (the reduced one is shared by test_engines and test_engines_mujoco)."""
    import crossval

    cache: dict[str, dict] = {}

    def get(engine: str) -> dict:
        if engine not in cache:
            cache[engine] = crossval.plant_ensemble(engine, fmus)
        return cache[engine]

    return get


# The vcan suite needs a kernel with SocketCAN: it runs on its own, inside the QEMU guest
# (`make test-vcan`, part of `make test`) or as `pytest tests/vcan` where vcan0 exists.
collect_ignore = ["vcan"]
