"""The master itself, on the two mock FMUs with the hexapod's variable names (tests/mocks.py).

These tests do not need the real plant and controller: they check the Jacobi exchange exactly, quantisation,
parameter typing, error reports with the FMU's log messages, the CSV and the CLI's exit codes.
"""

from __future__ import annotations

import numpy as np
import pytest
from hexapod_cosim import ConfigError, CosimError, Master, read_csv, run_cosimulation
from hexapod_cosim.cli import main
from hexapod_cosim.fmu import Fmu, ValueBuffer
from mocks import JOINTS, LEGS, MOCK_GAIN

H = 0.01  # s, the mock controller's control.period


@pytest.fixture(scope="module")
def mock_run(mock_pair, tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "mock.csv"
    result = run_cosimulation(mock_pair, stop_time=1.0, output=out, progress=False)
    return result, out


def test_default_step_is_the_controllers_control_period(mock_run):
    result, _ = mock_run
    assert result.step == pytest.approx(H)
    assert len(result.data) == 101
    assert np.allclose(result.time, np.arange(101) * H)


def test_columns_are_time_and_every_output(mock_run, mock_pair):
    result, _ = mock_run
    cols = result.columns
    assert cols[0] == "time"
    assert "plant.leg[3].thigh.angle" in cols and "plant.body.height" in cols
    assert "controller.leg[6].shank.current" in cols and "controller.gait.support_set" in cols
    assert not any(c.endswith(".current") and c.startswith("plant.") for c in cols)  # inputs
    assert len(cols) == 1 + (18 * 2 + 7 + 12) + (1 + 18 * 2 + 6)


def test_jacobi_exchange(mock_run):
    """angle[k+1] = angle[k] + h * u_plant[k] with u_plant[k] = controller output at t_k, and the
    controller output at t_{k+1} = -K * angle[k] (the input it got at t_k)."""
    result, _ = mock_run
    for i in LEGS:
        for j in JOINTS:
            angle = result[f"plant.leg[{i}].{j}.angle"]
            current = result[f"controller.leg[{i}].{j}.current"]
            assert current[0] == 0.0
            assert np.allclose(current[1:], -MOCK_GAIN * angle[:-1], rtol=0, atol=1e-15)
            assert np.allclose(angle[1:], angle[:-1] + H * current[:-1], rtol=0, atol=1e-15)
    support = result["controller.gait.support_set"]
    assert list(support[:4]) == [1, 2, 1, 2]  # Integer output recorded


@pytest.mark.parametrize("order", [("plant", "controller"), ("controller", "plant")])
def test_gauss_seidel_exchange(mock_pair, order):
    """Plant first: the controller steps on the angle at t_{k+1} (current[k+1] = -K angle[k+1]);
    controller first: the plant steps on the current computed in the same step
    (angle[k+1] = angle[k] + h current[k+1])."""
    result = run_cosimulation(mock_pair, stop_time=0.2, progress=False, scheme="gauss-seidel", order=order)
    for i in LEGS:
        for j in JOINTS:
            angle = result[f"plant.leg[{i}].{j}.angle"]
            current = result[f"controller.leg[{i}].{j}.current"]
            if order[0] == "plant":
                assert np.allclose(angle[1:], angle[:-1] + H * current[:-1], rtol=0, atol=1e-15)
                assert np.allclose(current[1:], -MOCK_GAIN * angle[1:], rtol=0, atol=1e-15)
            else:
                assert np.allclose(current[1:], -MOCK_GAIN * angle[:-1], rtol=0, atol=1e-15)
                assert np.allclose(angle[1:], angle[:-1] + H * current[1:], rtol=0, atol=1e-15)
    assert np.allclose(result.time, np.arange(21) * H)


class _DoubledHeight(Fmu):
    """A mock plant whose body.height the master reads doubled: a subclass changes what a call
    does, as scripts/mujoco_plant.py does."""

    def reader(self, buf: ValueBuffer):
        inner = super().reader(buf)
        where = [k for k, vr in enumerate(buf.vr) if vr == self.variables["body.height"].valueReference]

        def call() -> None:
            inner()
            buf.values[where] *= 2.0

        return call


def test_the_master_takes_a_loaded_fmu_for_a_role(mock_pair):
    plain = run_cosimulation(mock_pair, stop_time=0.05, progress=False)
    doubled = run_cosimulation(
        {"plant": _DoubledHeight(mock_pair["plant"], "plant"), "controller": mock_pair["controller"]},
        stop_time=0.05,
        progress=False,
    )
    assert np.array_equal(doubled["plant.body.height"], 2.0 * plain["plant.body.height"])
    assert np.array_equal(doubled["plant.leg[1].thigh.angle"], plain["plant.leg[1].thigh.angle"])
    wrong = Fmu(mock_pair["plant"], "plant")
    with pytest.raises(ConfigError, match="given for the role 'controller'"):
        Master({"plant": mock_pair["plant"], "controller": wrong})
    assert wrong.slave is None  # the master closed it with the rest


def test_unknown_scheme_or_order_is_refused(mock_pair):
    with pytest.raises(ConfigError, match="unknown coupling scheme"):
        run_cosimulation(mock_pair, stop_time=0.1, progress=False, scheme="newton")
    with pytest.raises(ConfigError, match="must name each FMU once"):
        run_cosimulation(mock_pair, stop_time=0.1, progress=False, scheme="gauss-seidel", order=("plant",))


def test_csv_round_trip(mock_run):
    result, path = mock_run
    header = path.read_text().splitlines()[0].split(",")
    assert header == result.columns
    back = read_csv(path)
    assert back.dtype.names == result.data.dtype.names
    for name in ("time", "plant.leg[1].rotating.angle", "controller.gait.support_set"):
        assert np.allclose(back[name], result[name], rtol=1e-11, atol=1e-15)


def test_quantized_exchange(mock_pair):
    res = 0.004
    result = run_cosimulation(mock_pair, stop_time=0.2, quantize={"plant.leg[*].*.angle": res}, progress=False)
    assert len(result.quantize) == 18
    angle = result["plant.leg[2].thigh.angle"]
    current = result["controller.leg[2].thigh.current"]
    q = np.sign(angle / res) * np.floor(np.abs(angle / res) + 0.5) * res
    assert np.allclose(current[1:], -MOCK_GAIN * q[:-1], rtol=0, atol=1e-15)
    assert not np.allclose(current[1:], -MOCK_GAIN * angle[:-1], rtol=0, atol=1e-9)


def test_parameters_are_typed_and_applied(mock_pair):
    result = run_cosimulation(
        mock_pair,
        stop_time=0.1,
        parameters={"controller": {"control.mode": "2", "control.period": 0.02}, "plant.terrain.bump.enabled": "true"},
        progress=False,
    )
    assert result.step == pytest.approx(0.02)  # the default step follows control.period
    assert result.parameters["controller"]["control.mode"] == 2
    assert result.parameters["plant"]["terrain.bump.enabled"] is True
    assert result.parameter("controller.gait.stride") == pytest.approx(0.1)  # start value


@pytest.mark.parametrize(
    "parameters, message",
    [
        ({"plant.contact.frction": 0.3}, r"unknown variable 'contact.frction'.*did you mean 'contact.friction'"),
        ({"controller.control.mode": 1.5}, "is Integer"),
        ({"plant.terrain.bump.enabled": "maybe"}, "is Boolean"),
        ({"plant.body.x": 1.0}, "output .* cannot be set"),
        ({"robot.x": 1.0}, "unknown FMU role 'robot'"),
    ],
)
def test_bad_parameters(mock_pair, parameters, message):
    with pytest.raises(ConfigError, match=message):
        Master(mock_pair, parameters=parameters)


def test_refused_step_reports_the_fmu_message(mock_pair):
    with pytest.raises(CosimError) as info:
        run_cosimulation(mock_pair, stop_time=0.03, step=0.0015, progress=False)
    err = info.value
    assert err.call == "fmi2DoStep" and err.status == 3
    assert "plant (MockPlant)" in str(err)
    assert any("not a multiple of physics.step" in m.message for m in err.messages)
    assert "not a multiple of physics.step" in str(err)


def test_prepared_calls_report_like_checked_calls(mock_pair):
    """The step loop's prepared fmi2Set/fmi2Get/fmi2DoStep fail with the same CosimError as the
    checked calls: call, status, time, detail and the messages the FMU logged during that call
    (not older ones). After fmi2Error an FMU accepts only get, reset, terminate and free (FMI
    2.0.4 §2.1.5), so each call is made on an instance of its own."""

    def ready(fmu):
        fmu.instantiate()
        fmu.setup_experiment(0.0, 1.0)
        fmu.enter_initialization_mode()
        fmu.exit_initialization_mode()
        step = fmu.stepper()
        step(0.0, 0.01)
        assert fmu.time == 0.01
        # a message nobody collected (a NaN input is held, with a warning): it must not
        # appear in the next call's report
        inputs = fmu.buffer(fmu.names("input")[:1], "Real")
        inputs.values[0] = np.nan
        assert fmu.c_function("fmi2SetReal")(fmu.slave.component, inputs.vr, inputs.n, inputs._c_values) == 1
        outputs = fmu.buffer(fmu.names("output")[:3], "Real")  # an output cannot be set
        outputs.values[:] = 0.0
        return step, outputs, ValueBuffer("Real", [10_000])

    cases = [
        (lambda f, s, o, u: f.writer(o)(), lambda f, s, o, u: f.write(o), "fmi2SetReal", "cannot be set"),
        (lambda f, s, o, u: f.reader(u)(), lambda f, s, o, u: f.read(u), "fmi2GetReal", "unknown value reference"),
        (
            lambda f, s, o, u: s(0.5, 0.01),
            lambda f, s, o, u: f.do_step(0.5, 0.01),
            "fmi2DoStep",
            "end of the previous step",
        ),
    ]
    for prepared_call, checked_call, name, reason in cases:
        errors = []
        for call in (prepared_call, checked_call):
            with Fmu(mock_pair["plant"], "plant") as fmu:
                step, outputs, unknown = ready(fmu)
                with pytest.raises(CosimError) as info:
                    call(fmu, step, outputs, unknown)
                assert fmu.time == 0.01  # a failed step does not advance the time
            errors.append(info.value)
        p, c = errors
        assert (p.call, p.status, p.time, p.detail) == (c.call, c.status, c.time, c.detail)
        assert p.call == name and p.status == 3
        assert [m.message for m in p.messages] == [m.message for m in c.messages]
        assert len(p.messages) == 1 and reason in p.messages[0].message
        assert str(p) == str(c)
    assert p.time == 0.5 and p.detail == "step 0.01 s"


def test_stop_not_a_multiple_of_the_step(mock_pair):
    with pytest.raises(ConfigError, match="whole number of communication steps"):
        run_cosimulation(mock_pair, stop_time=0.015, step=0.01)


def test_cli_run_and_errors(mock_pair, tmp_path, capsys):
    out = tmp_path / "cli.csv"
    args = ["run", "--plant", str(mock_pair["plant"]), "--controller", str(mock_pair["controller"])]
    assert main(args + ["--stop", "0.1", "--out", str(out), "--set", "controller.gait.cycles=2"]) == 0
    assert read_csv(out)["time"][-1] == pytest.approx(0.1)
    capsys.readouterr()

    assert main(args + ["--stop", "0.1", "--set", "plant.no.such=1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unknown variable 'no.such'" in err[0]

    assert main(args + ["--stop", "0.03", "--step", "0.0015"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "fmi2DoStep" in err[0] and "physics.step" in err[0]

    assert main(args + ["--stop", "0.1", "--quantize", "plant.nothing=0.1"]) == 2
    assert "matches no exchanged variable" in capsys.readouterr().err


def test_cli_plot(mock_run, tmp_path, capsys):
    _, csv = mock_run
    assert main(["plot", str(csv), "--out", str(tmp_path / "report"), "--leg", "1", "--leg", "4"]) == 0
    names = sorted(p.name for p in (tmp_path / "report").iterdir())
    assert names == ["body_6dof.png", "foot_forces.png", "leg1_joints.png", "leg4_joints.png"]
    assert all((tmp_path / "report" / n).stat().st_size > 10_000 for n in names)
