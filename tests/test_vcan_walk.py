"""The 20 s walk over vcan0 (tests/vcan, run in the QEMU guest before this suite: `make test`)
against the direct co-simulation WITHOUT quantisation, on the host.

The guest suite already shows the walk equals the direct co-simulation with the bus's
quantisation to 1e-9 (same emulated CPU, so bit for bit). Here the question is how far the
quantisation itself moves the robot. The DBC's resolutions (1e-4 rad, 1e-4 m, 1 mA, 0.01 N) act
as sensor and command noise of half an LSB. Measured over these 20 s (2026-12-15): x 1.8 mm,
y 1.7 mm, yaw 6.9 mrad, pitch 0.48 mrad, roll 0.27 mrad, height 0.09 mm. The bounds are about
twice that, and all at least 20x inside the paper's bands (height +-0.01 m, pitch/roll
+-0.02 rad); docs/decisions.md, "CAN quantisation".
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
WALK = REPO / "build" / "vcan" / "walk"
sys.path.insert(0, str(REPO / "tests" / "vcan"))

TOLERANCE = {"x": 5e-3, "y": 5e-3, "yaw": 15e-3, "pitch": 1e-3, "roll": 1e-3, "height": 0.5e-3}


@pytest.fixture(scope="module")
def walk(fmus):
    manifest = WALK / "manifest.json"
    if not manifest.is_file():
        pytest.fail(f"{manifest} is missing: run the vcan suite first (`make test-vcan`)", pytrace=False)
    m = json.loads(manifest.read_text())
    for role, path in fmus.items():
        if hashlib.sha256(Path(path).read_bytes()).hexdigest() != m["sha256"][role]:
            pytest.fail(f"{WALK} was made with another {role} FMU: run `make test-vcan` again", pytrace=False)
    from canhelp import read_log

    return m, read_log(WALK / "robot.csv")


def test_the_walk_over_vcan_stays_within_the_stated_tolerance_of_the_unquantised_cosimulation(walk, fmus):
    from hexapod_cosim.master import run_cosimulation

    m, robot = walk
    ref = run_cosimulation(
        fmus, stop_time=m["duration_s"], parameters={"controller": m["controller"], "plant": m["plant"]}, progress=False
    ).data
    assert ref.shape[0] == robot["time"].shape[0]
    for name, tol in TOLERANCE.items():
        dev = float(np.max(np.abs(robot[f"body.{name}"] - ref[f"plant.body.{name}"])))
        assert dev <= tol, f"body.{name}: {dev} > {tol}"
        # and the quantisation does change something (the comparison is not of a run with itself)
        assert dev > 0.0
