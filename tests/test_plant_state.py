"""The plant's FMU state (fmi2GetFMUstate / fmi2SetFMUstate) restores either engine bit for bit:
a rollback replays the same trajectory, as a master that retries a step or an optimiser expects."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ENGINES = {"reduced": 1, "rapier": 2}


@pytest.mark.parametrize("engine", ENGINES)
def test_a_restored_state_replays_the_same_trajectory(plant_fmu, engine):
    md = read_model_description(str(plant_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    currents = [vr[f"leg[{leg}].{j}.current"] for leg in range(1, 7) for j in ("rotating", "thigh", "shank")]
    unzip = extract(str(plant_fmu))
    slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzip,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=f"state-{engine}",
    )
    try:
        slave.instantiate()
        slave.setInteger([vr["physics.engine"]], [ENGINES[engine]])
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        h, t = 0.01, 0.0

        def run(n: int, t0: float) -> np.ndarray:
            rows = []
            for k in range(n):
                tk = t0 + k * h
                # currents that swing the legs, so that feet slide and lift
                slave.setReal(currents, [2.0 * np.sin(3.0 * tk + i) for i in range(18)])
                slave.doStep(tk, h)
                rows.append(slave.getReal(outputs))
            return np.asarray(rows)

        run(50, t)
        t = 0.5
        state = slave.getFMUstate()
        first = run(50, t)
        slave.setFMUstate(state)
        again = run(50, t)
        slave.freeFMUstate(state)
        assert np.array_equal(first, again), "the replay after fmi2SetFMUstate differs"
        assert np.ptp(first, axis=0).max() > 0, "the outputs did not move"
        slave.terminate()
    finally:
        slave.freeInstance()
        shutil.rmtree(unzip, ignore_errors=True)
