"""Misuse of the FMI 2.0 API through fmpy's low-level FMU2Slave: every wrong call must return an
error status AND log a message saying why (through the logger callback)."""

from __future__ import annotations

import math

import pytest
from fmiharness import LoggedSlave
from fmpy.fmi2 import fmi2Error

ROLES = ["plant_fmu", "controller_fmu"]


def _instantiated(path):
    logged = LoggedSlave(path)
    logged.instantiate()
    yield logged
    logged.close()


@pytest.fixture(params=ROLES)
def fmu(request):
    yield from _instantiated(request.getfixturevalue(request.param))


@pytest.fixture
def plant(plant_fmu):
    yield from _instantiated(plant_fmu)


@pytest.fixture
def controller(controller_fmu):
    yield from _instantiated(controller_fmu)


def _step(fmu):
    """A communication step the FMU accepts (s): its control.period or physics.step * 10."""
    names = {v.name for v in fmu.md.modelVariables}
    if "control.period" in names:
        return float(fmu.var("control.period").start)
    return 10 * float(fmu.var("physics.step").start)


def test_do_step_before_initialization(fmu):
    fmu.expect_error(fmu.slave.doStep, 0.0, _step(fmu))


def test_set_real_on_an_output(fmu):
    fmu.initialize()
    fmu.expect_error(fmu.slave.setReal, [fmu.first("output").valueReference], [1.0])


def test_unknown_value_reference(fmu):
    fmu.initialize()
    unknown = max(v.valueReference for v in fmu.md.modelVariables) + 1000
    fmu.expect_error(fmu.slave.getReal, [unknown])
    fmu.expect_error(fmu.slave.setReal, [unknown], [0.0])


@pytest.mark.parametrize("value", [math.nan, math.inf, 1e308])
def test_a_faulty_input_sample_is_held_with_a_warning(fmu, value):
    """A non-finite or out-of-range input is a faulty sample (a sensor, a bus): fmi2SetReal
    returns fmi2Warning with a message, the input keeps its value, the instance goes on."""
    fmu.initialize()
    vr = fmu.first("input").valueReference
    before = fmu.slave.getReal([vr])[0]
    n = len(fmu.messages)
    fmu.slave.setReal([vr], [value])  # fmpy raises for fmi2Discard and worse
    assert any(s == 1 and "keeps its previous value" in m for s, _, m in fmu.messages[n:]), fmu.messages[n:]
    assert fmu.slave.getReal([vr])[0] == before
    fmu.slave.doStep(0.0, _step(fmu))


def test_nan_parameter(fmu):
    param = fmu.first("parameter")
    fmu.expect_error(fmu.slave.setReal, [param.valueReference], [math.nan])


def test_do_step_not_at_the_end_of_the_previous_step(fmu):
    fmu.initialize()
    h = _step(fmu)
    fmu.slave.doStep(0.0, h)
    fmu.expect_error(fmu.slave.doStep, 5 * h, h)


@pytest.mark.parametrize("size", [0.0, -0.01])
def test_do_step_with_zero_or_negative_step(fmu, size):
    fmu.initialize()
    fmu.expect_error(fmu.slave.doStep, 0.0, size)


def test_a_step_that_needs_too_many_physics_steps_is_refused(plant):
    """A step of 1e5 s is 2e8 physics steps: refused at once (fmi2Error), not hours of work."""
    plant.initialize()
    new = plant.expect_error(plant.slave.doStep, 0.0, 1e5)
    assert any("at most 10000000" in msg for _, _, msg in new), new


def test_swing_fraction_outside_0_1_is_refused_when_set(controller):
    new = controller.expect_error(controller.slave.setReal, [controller.vr("gait.swing_travel_end")], [1.2])
    assert any("value 1.2 for variable 'gait.swing_travel_end' is outside [0.0, 1.0]" in msg for _, _, msg in new), new
    assert controller.slave.getReal([controller.vr("gait.swing_travel_end")]) == [0.95]  # unchanged


def test_first_swing_other_than_1_or_2_is_refused(controller):
    vr = controller.vr("gait.first_swing")
    new = controller.expect_error(controller.slave.setInteger, [vr], [3])
    assert any("'gait.first_swing' is outside [1, 2]" in msg for _, _, msg in new), new
    assert controller.slave.getInteger([vr]) == [2]  # unchanged


def test_swing_profile_that_is_no_swing_is_refused_at_initialization(controller):
    controller.slave.setupExperiment(startTime=0.0)
    controller.slave.setReal([controller.vr("gait.swing_travel_start")], [0.6])
    controller.slave.setReal([controller.vr("gait.swing_travel_end")], [0.5])
    controller.slave.enterInitializationMode()
    new = controller.expect_error(controller.slave.exitInitializationMode)
    assert any("travel_start (0.6) < travel_end (0.5)" in msg for _, _, msg in new), new


@pytest.mark.parametrize("role", ROLES)
def test_wrong_guid_at_instantiate(role, request):
    logged = LoggedSlave(request.getfixturevalue(role), guid="{00000000-0000-0000-0000-000000000000}")
    try:
        with pytest.raises(Exception, match="Failed to instantiate"):
            logged.instantiate()
        assert logged.messages, "fmi2Instantiate failed without logging why"
        assert any(s >= fmi2Error for s, _, _ in logged.messages)
    finally:
        logged.instantiated = False
        logged.close()


def test_reset_returns_to_start_values(fmu):
    md = fmu.md
    tunable = [
        v for v in md.modelVariables if v.type == "Real" and v.causality == "parameter" and v.variability == "tunable"
    ]
    inputs = [v for v in md.modelVariables if v.type == "Real" and v.causality == "input"]
    outputs = [v.valueReference for v in md.modelVariables if v.type == "Real" and v.causality == "output"]
    with_start = [
        v
        for v in md.modelVariables
        if v.type == "Real" and v.start is not None and v.causality in ("parameter", "input")
    ]

    # a reference: the outputs right after initialisation with the start values
    reference = LoggedSlave(fmu.path, instance="reference")
    try:
        reference.instantiate()
        reference.initialize()
        initial_outputs = reference.slave.getReal(outputs)
    finally:
        reference.close()

    # change tunable parameters (before initialisation) and inputs, advance the time
    for v in tunable:
        fmu.slave.setReal([v.valueReference], [float(v.start) * 1.05])
    fmu.initialize()
    for v in inputs:
        fmu.slave.setReal([v.valueReference], [float(v.start or 0.0) + 0.1])
    h = _step(fmu)
    for k in range(5):
        fmu.slave.doStep(k * h, h)

    fmu.slave.reset()
    fmu.slave.setupExperiment(startTime=0.0)
    fmu.slave.enterInitializationMode()
    values = fmu.slave.getReal([v.valueReference for v in with_start])
    for v, value in zip(with_start, values):
        assert value == pytest.approx(float(v.start)), f"{v.name} = {value} after reset, start {v.start}"
    fmu.slave.exitInitializationMode()
    assert fmu.slave.getReal(outputs) == pytest.approx(initial_outputs, abs=1e-12)
    fmu.slave.doStep(0.0, h)  # time is back at 0


def test_set_debug_logging_with_unknown_category(fmu):
    fmu.expect_error(fmu.slave.setDebugLogging, True, ["logNoSuchCategory"])
    names = [c.name for c in fmu.md.logCategories]
    fmu.slave.setDebugLogging(True, names[:1])  # a known one is fine
