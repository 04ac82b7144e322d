"""The real-time start (and end) through the command line: a controller does not run its control law before
its robot's sensor frames come. Over python-can's udp_multicast bus in a private network
namespace (as ``tests/test_udp_multicast.py``), both drive protocols.

Criteria (written before the first run): a controller started 1 s before its robot waits for it
(its summary's ``start_wait_s`` at least 0.9 s), so every input of its log's first row holds the
robot's value (with CANopen drives the angles are the positions the master reads by SDO at its
start-up), it runs all its cycles and exits 0. Before, it stepped on its inputs' start values
until the robot came. A controller whose robot never comes exits 1 after ``--timeout`` with one
line naming the robot and the missing messages. ``--start now`` gives the old start back (a
bench test of the bus without sensors); lockstep refuses the option. And the end: a robot run
with ``--end-with-controller`` ends with its controller's run.
"""

from __future__ import annotations

import csv
import json
import time

import pytest
from netns import BRIDGE, quote, require_bridge_and_unshare, run_in_netns

DURATION = 3.0


@pytest.mark.parametrize("drives", ["dbc", "canopen"])
def test_a_controller_started_first_waits_for_its_robot(tmp_path, fmus, drives):
    require_bridge_and_unshare()
    common = ["--bus", "udp_multicast", "--mode", "realtime", "--drives", drives]
    ctrl = [
        str(BRIDGE), "controller", "--fmu", str(fmus["controller"]), *common, "--duration", str(DURATION),
        "--set", "control.mode=3", "--log", str(tmp_path / "c.csv"), "--summary", str(tmp_path / "c.json"),
    ]  # fmt: skip
    robot = [str(BRIDGE), "robot", "--fmu", str(fmus["plant"]), *common, "--duration", str(DURATION + 2)]
    script = (
        f"{quote(ctrl)} 2> {tmp_path}/c.err & c=$!; sleep 1; "
        f"{quote(robot)} 2> {tmp_path}/r.err & r=$!; "
        f"wait $c; echo $? > {tmp_path}/c.rc; kill -TERM $r; wait $r; exit 0"
    )
    p = run_in_netns(script, timeout=120)
    assert p.returncode == 0, p.stderr
    err = (tmp_path / "c.err").read_text()
    assert (tmp_path / "c.rc").read_text().strip() == "0", err
    summary = json.loads((tmp_path / "c.json").read_text())
    assert summary["start_wait_s"] >= 0.9 and summary["cycles"] == round(DURATION / 0.01), summary
    first = next(csv.DictReader((tmp_path / "c.csv").open()))
    inputs = [n for n in first if n.endswith(".angle") or n.startswith("body.") or n.endswith(".force")]
    assert len(inputs) == 18 + 6 + 6, inputs
    assert all(first[n] != "" for n in inputs), {n: first[n] for n in inputs if first[n] == ""}
    assert "s of start-up)" in err, err


def test_a_controller_whose_robot_never_comes_exits_1_after_its_timeout(tmp_path, fmus):
    require_bridge_and_unshare()
    ctrl = [
        str(BRIDGE), "controller", "--fmu", str(fmus["controller"]), "--bus", "udp_multicast",
        "--mode", "realtime", "--duration", "2", "--timeout", "1", "--summary", str(tmp_path / "c.json"),
    ]  # fmt: skip
    began = time.monotonic()
    p = run_in_netns(f"{quote(ctrl)}", timeout=60)
    assert p.returncode == 1 and time.monotonic() - began < 10, p.stderr
    last = p.stderr.strip().splitlines()[-1]
    head = "can-bridge: real-time start: no whole set of frames from Robot within 1.0 s; missing "
    assert last.startswith(head), last
    assert "Posture" in last and "--timeout" in last, last


def test_start_now_runs_a_controller_without_its_robot_and_lockstep_refuses_it(tmp_path, fmus):
    # `--start now` is the old start (a bench test of the bus without sensors): the cycles run
    # at once, on the inputs' start values (no value in the log's first row)
    require_bridge_and_unshare()
    ctrl = [
        str(BRIDGE), "controller", "--fmu", str(fmus["controller"]), "--bus", "udp_multicast",
        "--mode", "realtime", "--duration", "0.5", "--start", "now",
        "--log", str(tmp_path / "c.csv"), "--summary", str(tmp_path / "c.json"),
    ]  # fmt: skip
    p = run_in_netns(f"{quote(ctrl)}", timeout=60)
    assert p.returncode == 0, p.stderr
    summary = json.loads((tmp_path / "c.json").read_text())
    assert summary["cycles"] == 50 and summary["start_wait_s"] < 0.5, summary
    first = next(csv.DictReader((tmp_path / "c.csv").open()))
    assert first["body.height"] == "" and first["leg[1].thigh.angle"] == "", first
    lockstep = [*ctrl[:7], "lockstep", *ctrl[8:]]
    p = run_in_netns(f"{quote(lockstep)}", timeout=60)
    last = p.stderr.strip().splitlines()[-1]
    assert p.returncode == 1 and "--start applies in real time" in last, p.stderr


@pytest.mark.parametrize("drives", ["dbc", "canopen"])
def test_a_robot_run_with_end_with_controller_ends_with_its_controller(tmp_path, fmus, drives):
    # Criterion (written before the first run): a robot given 30 s and --end-with-controller
    # beside a controller run for 2 s ends cleanly (exit 0, one line saying so) at the cycle the
    # controller's last set came, within 1 s of the controller's 200 cycles
    require_bridge_and_unshare()
    common = ["--bus", "udp_multicast", "--mode", "realtime", "--drives", drives]
    robot = [
        str(BRIDGE), "robot", "--fmu", str(fmus["plant"]), *common, "--duration", "30", "--end-with-controller",
        "--summary", str(tmp_path / "r.json"),
    ]  # fmt: skip
    ctrl = [str(BRIDGE), "controller", "--fmu", str(fmus["controller"]), *common, "--duration", "2"]
    script = (
        f"{quote(robot)} 2> {tmp_path}/r.err & r=$!; {quote(ctrl)} 2> {tmp_path}/c.err; echo $? > {tmp_path}/c.rc; "
        f"wait $r; echo $? > {tmp_path}/r.rc; exit 0"
    )
    p = run_in_netns(script, timeout=60)
    assert p.returncode == 0, p.stderr
    err = (tmp_path / "r.err").read_text()
    assert (tmp_path / "c.rc").read_text().strip() == "0", (tmp_path / "c.err").read_text()
    assert (tmp_path / "r.rc").read_text().strip() == "0", err
    summary = json.loads((tmp_path / "r.json").read_text())
    assert summary["ended_with_peer"] and summary["cycles"] == summary["controller_ended_at"], summary
    assert 200 <= summary["cycles"] <= 300, summary
    assert "this run ends with it (--end-with-controller)" in err, err


def test_end_with_controller_is_the_robots_and_real_time_only(tmp_path, fmus):
    require_bridge_and_unshare()
    base = ["--bus", "udp_multicast", "--duration", "1", "--end-with-controller"]
    for role, fmu, mode, message in [
        ("controller", fmus["controller"], "realtime", "--end-with-controller is the robot's, not the controller's"),
        ("robot", fmus["plant"], "lockstep", "--end-with-controller applies in real time"),
    ]:
        cmd = [str(BRIDGE), role, "--fmu", str(fmu), *base, "--mode", mode]
        p = run_in_netns(quote(cmd), timeout=60)
        assert p.returncode == 1 and message in p.stderr.strip().splitlines()[-1], p.stderr
