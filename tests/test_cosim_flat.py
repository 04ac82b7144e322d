"""Plant + controller co-simulated on flat ground: standing still and PD-only walking.

One co-simulation per scenario, shared by the tests of this module (module-scoped fixtures).
"""

from __future__ import annotations

import numpy as np
import pytest
from hexapod_cosim import run_cosimulation

SETTLE_S = 2.0  # s, the standing robot may settle this long before it must be still
STEP_S = 0.01  # s, communication step
WALK_CYCLES = 4


@pytest.fixture(scope="module")
def stand(fmus):
    return run_cosimulation(
        fmus,
        stop_time=10.0,
        step=STEP_S,
        parameters={"controller": {"control.mode": 1, "gait.cycles": 0}, "plant": {"terrain.bump.enabled": False}},
        progress=False,
    )


@pytest.fixture(scope="module")
def walk(fmus):
    return run_cosimulation(
        fmus,
        stop_time=40.0,
        step=STEP_S,
        parameters={
            "controller": {"control.mode": 1, "gait.cycles": WALK_CYCLES},
            "plant": {"terrain.bump.enabled": False},
        },
        progress=False,
    )


def _after(result, t0):
    return result.time >= t0 - 1e-9


def test_standing_height_is_steady(stand):
    height = stand["plant.body.height"][_after(stand, SETTLE_S)]
    assert np.all(np.isfinite(height))
    spread = height.max() - height.min()
    assert spread <= 1e-3, f"body.height varies by {spread * 1e3:.3f} mm after {SETTLE_S} s (limit 1 mm)"


@pytest.mark.parametrize("angle", ["pitch", "roll"])
def test_standing_attitude_is_steady(stand, angle):
    values = stand[f"plant.body.{angle}"][_after(stand, SETTLE_S)]
    spread = values.max() - values.min()
    assert spread <= 1e-3, f"body.{angle} varies by {spread * 1e3:.3f} mrad after {SETTLE_S} s (limit 1 mrad)"


def test_standing_run_has_no_nan(stand):
    for name in stand.columns:
        assert np.all(np.isfinite(stand[name])), f"{name} has NaN/inf"


def test_walk_advances_the_planned_distance(walk):
    stride = walk.parameter("controller.gait.stride")  # m, the model description's start value
    cycles = walk.parameter("controller.gait.cycles")
    assert cycles == WALK_CYCLES
    planned = stride * cycles
    y = walk["plant.body.y"]
    advanced = y[-1] - y[0]
    assert planned > 0
    assert abs(advanced - planned) <= 0.1 * planned, (
        f"the body advanced {advanced:.4f} m in y, planned {planned:.4f} m "
        f"(gait.stride {stride} m x {cycles} cycles), limit 10 %"
    )


def test_walk_no_foot_penetrates_more_than_5_mm(walk):
    worst = max(float(walk[f"plant.leg[{i}].foot.penetration"].max()) for i in range(1, 7))
    assert worst <= 0.005, f"a foot penetrated the ground by {worst * 1e3:.2f} mm (limit 5 mm)"


def test_walk_has_no_nan(walk):
    bad = [name for name in walk.columns if not np.all(np.isfinite(walk[name]))]
    assert not bad, f"non-finite values in {bad}"
