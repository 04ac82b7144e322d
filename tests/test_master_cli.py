"""The command line as a user runs it (a subprocess): bad input gives one line on stderr and a
non-zero exit status, never a traceback; a good run writes the CSV with the expected columns."""

from __future__ import annotations

import subprocess
import sys

import pytest
from conftest import REPO
from fmpy import read_model_description
from hexapod_cosim import read_csv


def cli(*args, cwd=REPO):
    return subprocess.run(
        [sys.executable, "-m", "hexapod_cosim", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


def assert_one_line_error(done, *fragments):
    assert done.returncode != 0, done
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got:\n{done.stderr}"
    assert "Traceback" not in done.stderr
    assert lines[0].startswith("error: ")
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


def test_missing_fmu(tmp_path):
    missing = tmp_path / "NoSuchPlant.fmu"
    done = cli("run", "--plant", missing, "--controller", tmp_path / "c.fmu", "--stop", "1")
    assert_one_line_error(done, str(missing), "not found")


def test_missing_stop_time(tmp_path, fmus):
    done = cli("run", "--plant", fmus["plant"], "--controller", fmus["controller"])
    assert_one_line_error(done, "stop time")


def test_unknown_scenario():
    assert_one_line_error(cli("run", "--scenario", "no_such_scenario_xyz"), "no_such_scenario_xyz")


def test_bad_scenario_file(tmp_path, fmus):
    bad = tmp_path / "bad.toml"
    bad.write_text('stop = "forty"\n')
    done = cli("run", "--scenario", bad, "--plant", fmus["plant"], "--controller", fmus["controller"])
    assert_one_line_error(done, "'stop' must be a number")


def test_unknown_variable_in_set(fmus):
    done = cli(
        "run",
        "--plant",
        fmus["plant"],
        "--controller",
        fmus["controller"],
        "--stop",
        "0.1",
        "--set",
        "plant.contact.no_such_parameter=1",
    )
    assert_one_line_error(done, "contact.no_such_parameter")


def test_parameter_out_of_its_range(fmus):
    done = cli(
        "run",
        "--plant",
        fmus["plant"],
        "--controller",
        fmus["controller"],
        "--stop",
        "0.1",
        "--set",
        "plant.contact.friction=-0.5",
    )
    assert_one_line_error(done, "contact.friction", "outside its range")
    assert done.returncode == 2


def test_unknown_variable_in_connection_table(fmus, tmp_path):
    table = tmp_path / "table.toml"
    table.write_text('[[connection]]\nfrom = "plant.leg[7].thigh.angle"\nto = "controller.leg[1].thigh.angle"\n')
    done = cli(
        "run",
        "--plant",
        fmus["plant"],
        "--controller",
        fmus["controller"],
        "--stop",
        "0.1",
        "--step",
        "0.01",
        "--connections",
        table,
    )
    assert_one_line_error(done, "leg[7].thigh.angle")


def test_step_the_plant_refuses(fmus):
    # 2e8 physics steps in one communication step: the plant refuses it (fmi2Error).
    done = cli(
        "run",
        "--plant",
        fmus["plant"],
        "--controller",
        fmus["controller"],
        "--stop",
        "1e5",
        "--step",
        "1e5",
    )
    assert_one_line_error(done, "fmi2DoStep")


@pytest.fixture(scope="module")
def csv_run(fmus, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "run.csv"
    done = cli(
        "run",
        "--plant",
        fmus["plant"],
        "--controller",
        fmus["controller"],
        "--stop",
        "0.5",
        "--step",
        "0.01",
        "--set",
        "controller.control.mode=1",
        "--out",
        out,
        "--no-progress",
    )
    assert done.returncode == 0, done.stderr
    return out


def test_csv_has_the_expected_columns(csv_run, fmus):
    header = csv_run.read_text().splitlines()[0].split(",")
    expected = ["time"]
    for role in ("plant", "controller"):
        md = read_model_description(str(fmus[role]))
        expected += [f"{role}.{v.name}" for v in md.modelVariables if v.causality == "output" and v.type != "String"]
    assert header == expected
    for name in (
        "plant.body.x",
        "plant.body.height",
        "plant.leg[1].thigh.angle",
        "plant.leg[6].foot.force",
        "controller.leg[1].thigh.current",
        "controller.ref.height",
        "controller.gait.phase",
    ):
        assert name in header
    data = read_csv(csv_run)
    assert len(data) == 51
    assert data["time"][-1] == pytest.approx(0.5)


def test_plot_of_the_csv(csv_run, tmp_path):
    done = cli("plot", csv_run, "--out", tmp_path / "report")
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "report" / "body_6dof.png").stat().st_size > 10_000
    assert (tmp_path / "report" / "leg1_joints.png").is_file()
