"""The mock FMUs of the tests: MockPlant.fmu and MockController.fmu, two tiny models with the
hexapod's variable names built with the project's own FMI layer (crate ``fmu-mocks``; their
dynamics are documented in ``fmu-mocks/src/lib.rs``). ``cargo xtask mocks`` (``make mocks``,
part of ``make test``) writes them to ``build/fmu-mock/``.
"""

from __future__ import annotations

import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
#: where the mocks are looked for; HEXAPOD_MOCK_DIR overrides build/fmu-mock
MOCK_DIR = Path(os.environ.get("HEXAPOD_MOCK_DIR", REPO / "build" / "fmu-mock"))

LEGS = range(1, 7)
JOINTS = ("rotating", "thigh", "shank")
#: gain of the mock controller: current = -MOCK_GAIN * angle (A/rad), fmu-mocks' MOCK_GAIN
MOCK_GAIN = 2.0


def mock_paths() -> dict[str, Path]:
    """The role -> path mapping of the two mocks; a missing one is an error naming the command."""
    paths = {"plant": MOCK_DIR / "MockPlant.fmu", "controller": MOCK_DIR / "MockController.fmu"}
    missing = [str(p) for p in paths.values() if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"{', '.join(missing)} missing: build them with `cargo xtask mocks` (make test does)")
    return paths
