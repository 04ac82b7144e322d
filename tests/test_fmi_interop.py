"""The FMUs behave the same in every importer (issue 10): the call patterns of other FMI tools,
reproduced with fmpy's low-level API, independently of the project's master.

* Initialization Mode: outputs and calculated parameters are valid before
  fmi2ExitInitializationMode (FMI 2.0, 4.2.4; fmpy.ssp and several tools read them there).
* Time: the internal grids are absolute, so summed time (OMSimulator: ``t += h`` and a final
  sliver step), random step sizes and the project's master all end at the same state, bit for bit.
* ModelStructure: no output depends directly on an input (declared ``dependencies=""``, and
  measured: setting an input without a step changes no output).
* Serialized FMU states resume in another process bit for bit; bad blobs are refused.
* Status queries and edge cases as FMI 2.0.4 says; only fmi2* symbols exported.
* No silent NaN: a faulty sample is held, absurd parameters are refused.
* The SSP of the system validates against SSP 1.0 and runs in fmpy.ssp.
* The importer matrix: the project's master, an independent master that sums time like
  OMSimulator (bit-identical to it), independent Gauss-Seidel masters in both orders
  (bit-identical to the project's Gauss-Seidel), fmpy.ssp on the SSP, and fmpy.simulate_fmu
  on the plant alone with a stop time that is not a multiple of the step.
"""

from __future__ import annotations

import math
import random
import shutil
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmiharness import LoggedSlave
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Discard, fmi2DoStepStatus, fmi2LastSuccessfulTime, fmi2PendingStatus
from hexapod_cosim import connections as conn
from hexapod_cosim.master import run_cosimulation

ROLES = ["plant_fmu", "controller_fmu"]

#: The 34 functions a Co-Simulation FMU's binary defines (FMI 2.0.4, fmi2Functions.h: the
#: common functions and the Co-Simulation functions).
FMI2_CS_FUNCTIONS = {
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
}


class Slave(LoggedSlave):
    """A LoggedSlave with the value helpers these tests need."""

    def names(self, causality, kind="Real"):
        return [v for v in self.md.modelVariables if v.causality == causality and v.type == kind]

    def reals(self, variables):
        return np.array(self.slave.getReal([v.valueReference for v in variables]))

    def setup(self, start=0.0, stop=None, parameters=None):
        self.slave.setupExperiment(startTime=start, stopTime=stop)
        for name, value in (parameters or {}).items():
            self.slave.setReal([self.vr(name)], [value])
        self.slave.enterInitializationMode()


@pytest.fixture(params=ROLES)
def fmu(request):
    s = Slave(request.getfixturevalue(request.param))
    s.instantiate()
    yield s
    s.close()


def _slave(path, instance):
    s = Slave(path, instance=instance)
    s.instantiate()
    return s


# -- 1. Initialization Mode --------------------------------------------------------------------


def test_initial_unknowns_are_valid_in_initialization_mode(fmu):
    params = (
        {"initial.y": 0.125, "initial.yaw": 0.01}
        if "initial.y" in {v.name for v in fmu.md.modelVariables}
        else {"gait.height_offset": 0.01}
    )
    fmu.setup(parameters=params)
    unknowns = fmu.names("output") + fmu.names("calculatedParameter")
    during = fmu.reals(unknowns)
    fmu.slave.exitInitializationMode()
    after = fmu.reals(unknowns)
    differ = [v.name for v, a, b in zip(unknowns, during, after) if a.tobytes() != b.tobytes()]
    assert not differ, f"read in Initialization Mode differs from after exit: {differ[:8]}"
    if "initial.y" in params:
        by_name = dict(zip((v.name for v in unknowns), during))
        assert by_name["body.y"] == pytest.approx(0.125, abs=1e-9)
        assert by_name["body.height"] > 0.1, "the body stands on its legs, not at 0"
        angles = [by_name[f"leg[{i}].{j}.angle"] for i in range(1, 7) for j in ("rotating", "thigh", "shank")]
        assert any(a != 0.0 for a in angles), "the joint angles are the initial pose's, not zeros"


def test_a_set_in_initialization_mode_is_seen_by_the_next_read(plant_fmu):
    s = _slave(plant_fmu, "init-set")
    try:
        s.setup()
        y = s.var("body.y")
        assert s.reals([y])[0] == 0.0
        s.slave.setReal([s.vr("initial.y")], [0.5])
        assert s.reals([y])[0] == pytest.approx(0.5, abs=1e-9)
    finally:
        s.close()


# -- 2. Any positive communication step, anchored to absolute time -----------------------------


def _alone(path, steps, instance, stop=10.0):
    """Run an FMU alone from 0 with the given communication steps (s) and constant inputs; its
    outputs at the end."""
    s = _slave(path, instance)
    try:
        s.setup(stop=stop)
        s.slave.exitInitializationMode()
        # Constant inputs that make things move (currents on the plant's joints, angle errors on
        # the controller's), so a lost or extra internal step shows.
        inputs = [v.valueReference for v in s.names("input")]
        s.slave.setReal(inputs, [0.05 * (k % 3 - 1) for k in range(len(inputs))])
        clock = [0.0]  # the time so far, read by the step generator
        for h in steps(lambda: clock[0]):
            s.slave.doStep(clock[0], h)
            clock[0] += h
        return clock[0], s.reals(s.names("output"))
    finally:
        s.close()


def _summed(h, stop):
    """OMSimulator's pattern: t += h while t < stop, then the sliver that is left."""

    def steps(now):
        while now() < stop:
            yield min(h, stop - now()) if stop - now() < h else h

    return steps


def _multiplied(h, stop):
    n = round(stop / h)

    def steps(now):
        for k in range(n):
            yield (k + 1) * h - k * h

    return steps


def _random(stop, seed):
    rng = random.Random(seed)
    points = sorted(rng.uniform(0.0, stop) for _ in range(400)) + [stop]

    def steps(now):
        last = 0.0
        for p in points:
            yield p - last
            last = p

    return steps


def test_summed_sliver_and_random_steps_end_at_the_same_grid_state(fmu):
    stop = 10.0
    path = fmu.path
    t_ref, reference = _alone(path, _multiplied(0.01, stop), "grid-ref", stop)
    runs = {
        "summed (t += 0.01, final sliver)": _summed(0.01, stop),
        "random steps": _random(stop, 1),
        "0.5 ms steps": _multiplied(5e-4, stop),
        "3.7 ms steps": _summed(0.0037, stop),
    }
    for label, steps in runs.items():
        t, out = _alone(path, steps, f"grid-{label[:6]}", stop)
        assert t == pytest.approx(stop, abs=1e-9)
        assert out.tobytes() == reference.tobytes(), f"{label}: ends in another state than multiplied time"


def test_the_omsimulator_sliver_step_is_accepted(plant_fmu):
    s = _slave(plant_fmu, "sliver")
    try:
        s.setup(stop=10.0)
        s.slave.exitInitializationMode()
        t = 9.999999999999831
        # jump to just before the end with one (long but bounded) step, then the sliver
        s.slave.doStep(0.0, t)
        s.slave.doStep(t, 1.69e-13)
    finally:
        s.close()


# -- 3. Output dependencies -------------------------------------------------------------------


def _model_structure(path):
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    variables = root.find("ModelVariables").findall("ScalarVariable")
    return root, variables


def test_outputs_declare_no_direct_dependency(fmu):
    root, variables = _model_structure(fmu.path)
    outputs = root.find("ModelStructure/Outputs").findall("Unknown")
    assert outputs and all(u.get("dependencies") == "" for u in outputs)
    exact = [
        str(i + 1)
        for i, v in enumerate(variables)
        if v.get("causality") != "input"
        and (v.get("initial") == "exact" or (v.get("causality") == "parameter" and v.get("initial") is None))
    ]
    for u in root.find("ModelStructure/InitialUnknowns").findall("Unknown"):
        assert u.get("dependencies").split() == exact, "initial unknowns depend on the parameters only"


def test_setting_inputs_changes_no_output_without_a_step(fmu):
    """The measurement behind ``dependencies=""``: in Initialization Mode and between steps."""
    fmu.setup()
    outputs = fmu.names("output")
    inputs = [v.valueReference for v in fmu.names("input")]
    before = fmu.reals(outputs)
    fmu.slave.setReal(inputs, [0.3] * len(inputs))
    assert fmu.reals(outputs).tobytes() == before.tobytes(), "Initialization Mode"
    fmu.slave.exitInitializationMode()
    fmu.slave.doStep(0.0, 0.01)
    before = fmu.reals(outputs)
    fmu.slave.setReal(inputs, [-0.2] * len(inputs))
    assert fmu.reals(outputs).tobytes() == before.tobytes(), "between steps"


def test_fmpy_validates_the_model_descriptions(fmu):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmu.path)) == []


# -- 5. Status queries and edge cases ---------------------------------------------------------


def test_unavailable_status_kinds_are_discard_and_the_instance_goes_on(fmu):
    fmu.setup()
    fmu.slave.exitInitializationMode()
    for kind in (fmi2DoStepStatus, fmi2PendingStatus):
        with pytest.raises(FMICallException) as info:
            fmu.slave.getStatus(kind)
        assert info.value.status == fmi2Discard
    with pytest.raises(FMICallException) as info:
        fmu.slave.getIntegerStatus(fmi2LastSuccessfulTime)
    assert info.value.status == fmi2Discard
    fmu.slave.doStep(0.0, 0.01)
    assert fmu.slave.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(0.01)


@pytest.mark.parametrize("name", ["", "   "])
def test_a_blank_instance_name_is_refused(plant_fmu, name):
    s = Slave(plant_fmu, instance="blank")
    s.slave.instanceName = name
    try:
        with pytest.raises(Exception, match="Failed to instantiate"):
            s.instantiate()
    finally:
        s.close()


def test_huge_steps_and_start_times_are_refused_not_hung(fmu):
    fmu.setup()
    fmu.slave.exitInitializationMode()
    with pytest.raises(FMICallException):
        fmu.slave.doStep(0.0, 1e300)
    other = Slave(fmu.path, instance="far")
    other.instantiate()
    try:
        other.slave.setupExperiment(startTime=1e300)
        other.slave.enterInitializationMode()
        with pytest.raises(FMICallException):
            other.slave.exitInitializationMode()
        assert any("too coarse" in m for _, _, m in other.messages), other.messages
    finally:
        other.close()


def test_only_fmi2_functions_are_exported(fmu, tmp_path):
    if shutil.which("nm") is None:
        pytest.fail("nm (binutils) is needed to list the exported symbols")
    so = next((Path(fmu.unzipdir) / "binaries" / "linux64").glob("*.so"))
    out = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True).stdout
    exported = {line.split()[-1] for line in out.splitlines() if line.strip()}
    assert exported == FMI2_CS_FUNCTIONS, (
        f"extra: {sorted(exported - FMI2_CS_FUNCTIONS)}, missing: {sorted(FMI2_CS_FUNCTIONS - exported)}"
    )


# -- 6. No silent NaN ---------------------------------------------------------------------------


def test_an_overflowing_encoder_sample_is_held_and_the_controller_recovers(controller_fmu):
    """One encoder sample of 1e308 rad for one step, then the true value again: the sample is
    held (fmi2Warning), every output stays finite, and the run equals the clean one bit for bit
    (the held value is the previous, here constant, angle)."""

    def run(fault_at):
        s = _slave(controller_fmu, f"enc{fault_at}")
        try:
            s.setup()
            s.slave.exitInitializationMode()
            angle = s.vr("leg[1].thigh.angle")
            start = s.slave.getReal([angle])[0]
            outputs = s.names("output")
            for k in range(300):
                s.slave.setReal([angle], [1e308 if k == fault_at else start])
                s.slave.doStep(k * 0.01, 0.01)
                values = s.reals(outputs)
                assert np.isfinite(values).all(), f"step {k}: non-finite outputs"
            return values, s.messages
        finally:
            s.close()

    clean, _ = run(-1)
    faulty, messages = run(150)
    assert any(status == 1 and "keeps its previous value" in m for status, _, m in messages)
    assert faulty.tobytes() == clean.tobytes()


@pytest.mark.parametrize("name", ["geometry.lis", "geometry.l1"])
def test_absurd_geometry_is_refused(fmu, name):
    with pytest.raises(FMICallException):
        fmu.slave.setReal([fmu.vr(name)], [1e308])
    assert any("is outside" in m for _, _, m in fmu.messages)


def test_every_parameter_has_a_physical_range(fmu):
    missing = [
        v.name
        for v in fmu.md.modelVariables
        if v.causality in ("parameter", "input") and v.type in ("Real", "Integer") and (v.min is None or v.max is None)
    ]
    assert not missing, f"without min/max: {missing}"


# -- 8. Importers: the project's master and a master that sums time like OMSimulator ----------


def _summing_master(fmus, stop, h, order=None):
    """A master written against fmpy's low-level API (not hexapod_cosim's), summing time as
    OMSimulator does: Jacobi, or Gauss-Seidel in ``order`` (roles); returns the outputs of both
    FMUs at the end."""
    table = conn.load_table(None)
    slaves = {role: _slave(path, f"sum-{role}") for role, path in fmus.items()}

    def getter(s, kind):
        return s.slave.getReal if kind == "Real" else s.slave.getInteger if kind == "Integer" else s.slave.getBoolean

    def setter(s, kind):
        return s.slave.setReal if kind == "Real" else s.slave.setInteger if kind == "Integer" else s.slave.setBoolean

    try:
        for s in slaves.values():
            s.setup(stop=stop)
        for s in slaves.values():
            s.slave.exitInitializationMode()
        links = [
            (
                slaves[c.src_role],
                slaves[c.src_role].vr(c.src_name),
                c.dst_role,
                slaves[c.dst_role].vr(c.dst_name),
                slaves[c.src_role].var(c.src_name).type,
            )
            for c in table
        ]

        def feed(role=None):
            """Set the inputs (of ``role`` only, when given) from the sources' current outputs."""
            values = [
                (dst_role, dvr, kind, getter(src, kind)([svr])[0])
                for src, svr, dst_role, dvr, kind in links
                if role is None or dst_role == role
            ]
            for dst_role, dvr, kind, v in values:
                setter(slaves[dst_role], kind)([dvr], [v])

        t = 0.0
        while t < stop - 1e-12:
            step = min(h, stop - t)
            if order is None:
                feed()
                for s in slaves.values():
                    s.slave.doStep(t, step)
            else:
                for role in order:
                    feed(role)
                    slaves[role].slave.doStep(t, step)
            t += step
        return {
            role: dict(zip((v.name for v in s.names("output")), s.reals(s.names("output"))))
            for role, s in slaves.items()
        }
    finally:
        for s in slaves.values():
            s.close()


def _differ(independent, result):
    last = result.data[-1]
    return [
        f"{role}.{name}"
        for role, values in independent.items()
        for name, v in values.items()
        if np.float64(v).tobytes() != np.float64(last[f"{role}.{name}"]).tobytes()
    ]


def test_summed_time_master_equals_the_project_master_bit_for_bit(fmus):
    stop, h = 3.0, 0.01
    differ = _differ(_summing_master(fmus, stop, h), run_cosimulation(fmus, stop_time=stop, step=h, progress=False))
    assert not differ, f"{len(differ)} outputs differ, e.g. {differ[:6]}"


@pytest.mark.parametrize(
    "order", [("plant", "controller"), ("controller", "plant")], ids=["plant-first", "controller-first"]
)
def test_an_independent_gauss_seidel_master_equals_the_project_one(fmus, order):
    stop, h = 3.0, 0.01
    ours = run_cosimulation(fmus, stop_time=stop, step=h, progress=False, scheme="gauss-seidel", order=order)
    differ = _differ(_summing_master(fmus, stop, h, order=order), ours)
    assert not differ, f"{len(differ)} outputs differ, e.g. {differ[:6]}"


def test_fmpy_simulate_fmu_with_a_stop_time_not_a_multiple_of_the_step(plant_fmu):
    from fmpy import simulate_fmu

    result = simulate_fmu(str(plant_fmu), stop_time=1.0033, step_size=0.01, output=["body.height"])
    assert math.isfinite(result["body.height"][-1])
    assert result["time"][-1] == pytest.approx(1.0033)


# -- 4. Serialized FMU state --------------------------------------------------------------------

_RESUME = r"""
import sys
sys.path.insert(0, sys.argv[1])
from fmiharness import LoggedSlave
import numpy as np
path, blob_file, out_file, t0, t1 = sys.argv[2], sys.argv[3], sys.argv[4], float(sys.argv[5]), float(sys.argv[6])
s = LoggedSlave(path, instance="resumed")
s.instantiate()
state = s.slave.deSerializeFMUstate(open(blob_file, "rb").read())
s.slave.setFMUstate(state)
s.slave.freeFMUstate(state)
h = 0.01
for k in range(round((t1 - t0) / h)):
    s.slave.doStep(t0 + k * h, h)
outputs = [v.valueReference for v in s.md.modelVariables if v.causality == "output" and v.type == "Real"]
np.save(out_file, np.array(s.slave.getReal(outputs)))
s.close()
"""


def _drive(s, t0, t1, h=0.01):
    for k in range(round((t1 - t0) / h)):
        s.slave.doStep(t0 + k * h, h)


@pytest.mark.parametrize(
    "role, parameters",
    [("plant_fmu", {}), ("plant_fmu", {"physics.engine": 2}), ("controller_fmu", {})],
    ids=["plant-reduced", "plant-rapier", "controller"],
)
def test_a_serialized_state_resumes_in_another_process_bit_for_bit(request, tmp_path, role, parameters):
    """Serialize at 5 s, deserialize in a fresh instance of another process, go on to 10 s: the
    same bits as the uninterrupted run (constant inputs, so the FMU alone decides)."""
    path = request.getfixturevalue(role)
    s = _slave(path, "serialize")
    try:
        s.slave.setupExperiment(startTime=0.0)
        for name, value in parameters.items():
            s.slave.setInteger([s.vr(name)], [value])
        s.slave.enterInitializationMode()
        s.slave.exitInitializationMode()
        inputs = [v.valueReference for v in s.names("input")]
        s.slave.setReal(inputs, [0.05 * (k % 3 - 1) for k in range(len(inputs))])
        _drive(s, 0.0, 5.0)
        state = s.slave.getFMUstate()
        blob = bytes(s.slave.serializeFMUstate(state))
        s.slave.freeFMUstate(state)
        _drive(s, 5.0, 10.0)
        outputs = [v.valueReference for v in s.names("output")]
        uninterrupted = np.array(s.slave.getReal(outputs))
    finally:
        s.close()
    (tmp_path / "state.bin").write_bytes(blob)
    import sys

    done = subprocess.run(
        [
            sys.executable,
            "-c",
            _RESUME,
            str(Path(__file__).parent),
            str(path),
            str(tmp_path / "state.bin"),
            str(tmp_path / "out.npy"),
            "5.0",
            "10.0",
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    resumed = np.load(tmp_path / "out.npy")
    assert resumed.tobytes() == uninterrupted.tobytes()


def test_bad_serialized_states_are_refused_with_a_message(plant_fmu, controller_fmu):
    s = _slave(plant_fmu, "blob")
    try:
        s.setup()
        s.slave.exitInitializationMode()
        state = s.slave.getFMUstate()
        blob = bytes(s.slave.serializeFMUstate(state))
    finally:
        s.close()
    corrupted = bytearray(blob)
    corrupted[len(blob) // 2] ^= 0x10
    cases = {
        "truncated": (plant_fmu, blob[: len(blob) // 3], "corrupted or truncated"),
        "corrupted": (plant_fmu, bytes(corrupted), "checksum mismatch"),
        "empty": (plant_fmu, b"\0", "truncated"),
        "other FMU": (controller_fmu, blob, "of another model"),
    }
    for label, (path, bad, needle) in cases.items():
        other = _slave(path, f"bad-{label[:5]}")
        try:
            with pytest.raises(FMICallException) as info:
                other.slave.deSerializeFMUstate(bad)
            assert info.value.status == 3, label
            assert any(needle in m for _, _, m in other.messages), (label, other.messages)
        finally:
            other.close()


# -- 7. The coupled system as SSP ----------------------------------------------------------------


@pytest.fixture(scope="module")
def ssp_file(fmus, tmp_path_factory):
    from hexapod_cosim.ssp import write_ssp

    return write_ssp(tmp_path_factory.mktemp("ssp") / "Hexapod.ssp", fmus)


def test_the_ssp_validates_and_carries_the_connection_table(ssp_file, fmus):
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(ssp_file), validate=True)  # against the SSP 1.0 schema shipped with fmpy
    names = sorted(c.name for c in ssd.system.elements)
    assert names == ["controller", "plant"]
    table = conn.load_table(None)
    got = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    assert got == {(c.src_role, c.src_name, c.dst_role, c.dst_name) for c in table}
    with zipfile.ZipFile(ssp_file) as z:
        for path in fmus.values():
            assert z.read(f"resources/{path.name}") == path.read_bytes()


def _master_rows(fmus, n, h):
    return run_cosimulation(fmus, stop_time=n * h, step=h, progress=False).data


def test_fmpy_ssp_runs_the_system(ssp_file):
    from fmpy.ssp.simulation import simulate_ssp

    result = simulate_ssp(str(ssp_file), stop_time=2.0, step_size=0.01)
    assert np.isfinite(result["plant.body.height"]).all()
    assert 0.2 < result["plant.body.height"][-1] < 0.5


def test_fmpy_ssp_with_the_first_inputs_patched_equals_the_master(ssp_file, fmus, monkeypatch):
    """fmpy.ssp starts every connection at 0; started from the outputs after initialisation
    instead (what the project's master does), the same FMUs give the same bits."""
    from fmpy.ssp import simulation as sim

    original = sim.instantiate_fmu
    instantiated = []

    def instantiate_and_read_outputs(component, *args, **kwargs):
        original(component, *args, **kwargs)
        instantiated.append(component)
        for connector in component.connectors:
            if connector.kind == "output":
                connector.value = sim.get_value(component, connector.name)
        system = component.parent
        if len(instantiated) == len(sim.find_components(system)):  # the last one: feed the inputs
            for start, end in sim.get_connections(system):
                end.value = start.value

    monkeypatch.setattr(sim, "instantiate_fmu", instantiate_and_read_outputs)
    h, stop = 0.01, 2.0
    result = sim.simulate_ssp(str(ssp_file), stop_time=stop, step_size=h)
    # fmpy.ssp sums its time and labels each row with the start of the step it ends.
    n = len(result)
    ours = _master_rows(fmus, n, h)[-1]
    for column in ("plant.body.y", "plant.body.height", "plant.body.yaw", "controller.leg[1].thigh.current"):
        assert np.float64(result[column][-1]).tobytes() == np.float64(ours[column]).tobytes(), column
