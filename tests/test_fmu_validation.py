"""Each FMU on its own: fmpy's validation and a 1 s stand-alone simulation."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu


@pytest.mark.parametrize("which", ["plant_fmu", "controller_fmu"])
def test_validate_fmu_finds_no_problem(which, request):
    path = request.getfixturevalue(which)
    problems = validate_fmu(str(path))
    assert problems == [], "\n".join(problems)


def _outputs(path) -> list[str]:
    md = read_model_description(str(path))
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type != "String"]


def _simulate_alone(path, step: float, stop: float = 1.0, start_values=None):
    messages = []

    def logger(env, instance, status, category, message):
        messages.append((status, category.decode(), message.decode()))

    result = simulate_fmu(
        str(path),
        stop_time=stop,
        output_interval=step,
        output=_outputs(path),
        start_values=start_values or {},
        logger=logger,
    )
    errors = [m for m in messages if m[0] >= 3]
    assert not errors, errors
    return result


def test_plant_alone_with_zero_currents_stands(plant_fmu):
    # the current inputs keep their start value (0 A)
    result = _simulate_alone(plant_fmu, step=0.01)
    assert result["time"][-1] == pytest.approx(1.0)
    for name in result.dtype.names:
        assert np.all(np.isfinite(result[name])), f"{name} is not finite"
    height = result["body.height"]
    assert np.all(height > 0.0), "the body fell through the ground"
    assert np.all(result["body.z"] > 0.0)
    for i in range(1, 7):
        assert np.max(result[f"leg[{i}].foot.penetration"]) < 0.005


def test_controller_alone_with_default_inputs(controller_fmu):
    md = read_model_description(str(controller_fmu))
    period = next(float(v.start) for v in md.modelVariables if v.name == "control.period")
    result = _simulate_alone(controller_fmu, step=period)
    assert result["time"][-1] == pytest.approx(1.0)
    for name in result.dtype.names:
        assert np.all(np.isfinite(result[name])), f"{name} is not finite"
    for i in range(1, 7):
        for j in ("rotating", "thigh", "shank"):
            assert f"leg[{i}].{j}.current" in result.dtype.names
