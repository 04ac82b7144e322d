"""The controller's policies through the command line (`can-bridge controller --on-drive-fault`,
`--on-sensor-loss`), in real time over python-can's udp_multicast bus (a private network
namespace, as ``tests/test_udp_multicast.py``). Both drive protocols.

A fault of the drives is injected as a host stall: the controller process is stopped (SIGSTOP)
for 0.3 s mid-run, 30 of its 10 ms periods, so the robot's drives see no command for far longer
than their watchdog's 2 periods and latch a fault. Criteria (written before the first run): with
the default policy (`stop`) the controller exits 1 with one line on standard error that names
the fault, and its summary and log are written all the same; with `reset` (and
`--on-sensor-loss continue`, which riding out a stall takes: see below) it runs to its end,
exits 0, and every fault it counted was acknowledged and recovered from.

A lost robot is injected the same way on the other side: the robot process is stopped for
0.3 s. Criteria (written before the first run): with the default `--on-sensor-loss stop` the
controller exits 1 with one line naming the cycles, after 2 periods without the robot's frames
(the default timeout), log and summary written; with `continue` it runs to its end, exits 0,
counts the cycles it ran on held values (at least 20 of the 30 in one run: the two clocks'
phase and the robot's catch-up take a few), and warns of them.
"""

from __future__ import annotations

import json
import sys

import pytest
from netns import BRIDGE, quote, require_bridge_and_unshare, run_in_netns

#: The controller's run and when (s after its start) it is stopped, and for how long.
DURATION, STALL_AT, STALL = 4.0, 2.0, 0.3
CTRL = ["--set", "control.mode=3", "--set", "gait.cycles=1"]


def stalled_pair(tmp_path, fmus, drives, *policy, stalled="controller"):
    """The pair in real time with the controller (or the robot) stalled once; returns the
    controller's exit code, its standard error and its summary."""
    require_bridge_and_unshare()
    common = ["--bus", "udp_multicast", "--mode", "realtime", "--drives", drives]
    robot = [str(BRIDGE), "robot", "--fmu", str(fmus["plant"]), *common, "--duration", str(DURATION + 1)]
    ctrl = [
        str(BRIDGE),
        "controller",
        "--fmu",
        str(fmus["controller"]),
        *common,
        "--duration",
        str(DURATION),
        "--log",
        str(tmp_path / "controller.csv"),
        "--summary",
        str(tmp_path / "controller.json"),
        *CTRL,
        *policy,
    ]
    who = {"controller": "c", "robot": "r"}[stalled]
    script = (
        f"{quote(robot)} 2> {tmp_path}/robot.err & r=$!; "
        f"{quote(ctrl)} 2> {tmp_path}/controller.err & c=$!; "
        f"sleep {STALL_AT}; kill -STOP ${who}; sleep {STALL}; kill -CONT ${who}; "
        "wait $c; echo $? > " + f"{tmp_path}/controller.rc; kill -TERM $r; wait $r; exit 0"
    )
    p = run_in_netns(script, timeout=120)
    assert p.returncode == 0, p.stderr
    rc = int((tmp_path / "controller.rc").read_text())
    err = (tmp_path / "controller.err").read_text()
    summary = json.loads((tmp_path / "controller.json").read_text())
    return rc, err, summary


@pytest.mark.parametrize("drives", ["dbc", "canopen"])
def test_by_default_a_drive_fault_ends_the_controller_with_exit_1_and_its_message(tmp_path, fmus, drives):
    rc, err, summary = stalled_pair(tmp_path, fmus, drives)
    faults = summary["drive_faults"]
    assert rc == 1, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("can-bridge: fault of ") and "the run stops (--on-drive-fault stop" in last, err
    assert faults["policy"] == "stop" and faults["faults"] >= 1 and faults["stopped_by"] in last, faults
    # it stops at the cycle it sees the fault (CANopen: the TPDO may answer the previous SYNC)
    assert abs(summary["cycles"] - faults["first_fault_cycle"]) <= 1, summary
    assert 10 < summary["cycles"] < DURATION / 0.01, summary
    rows = (tmp_path / "controller.csv").read_text().strip().splitlines()
    assert len(rows) - 1 == summary["cycles"] + 1, "the log: every cycle that ran, and the outputs at its end"


@pytest.mark.parametrize("drives", ["dbc", "canopen"])
def test_with_reset_the_controller_recovers_its_drives_and_runs_to_the_end(tmp_path, fmus, drives):
    # Riding out a stall takes --on-sensor-loss continue, too: with the default `stop` this test
    # (CANopen) stopped once in CI on 2026-12-25 at the first two cycles after the stall, the
    # robot's frames of them not complete (1 deadline miss, cycles 194..=195).
    rc, err, summary = stalled_pair(tmp_path, fmus, drives, "--on-drive-fault", "reset", "--on-sensor-loss", "continue")
    faults = summary["drive_faults"]
    assert rc == 0, err
    assert summary["cycles"] == round(DURATION / 0.01), summary
    assert faults["policy"] == "reset" and faults["faults"] >= 1, faults
    assert faults["acknowledged"] == faults["faults"] == faults["recovered"], faults
    assert "acknowledging it (--on-drive-fault reset)" in err and "recovered at cycle" in err, err
    # it ran the stalled periods late, back to back, each past its deadline
    assert summary["timing"]["deadline_misses"] >= 20, summary["timing"]


@pytest.mark.parametrize("drives", ["dbc", "canopen"])
def test_by_default_a_lost_robot_ends_the_controller_with_exit_1_and_its_message(tmp_path, fmus, drives):
    rc, err, summary = stalled_pair(tmp_path, fmus, drives, stalled="robot")
    held = summary["held_sensor_cycles"]
    assert rc == 1, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("can-bridge: the robot's sensor frames did not come for 2 periods (cycles "), err
    assert held["policy"] == "stop" and held["timeout_periods"] == 2 and held["stopped_by"] in last, held
    # the robot is stopped STALL_AT s after both were launched; the controller's clock starts
    # start_wait_s after its FMU is loaded (it waits for the robot's first frames)
    assert abs(summary["cycles"] - (STALL_AT - summary["start_wait_s"]) / 0.01) <= 20, summary
    rows = (tmp_path / "controller.csv").read_text().strip().splitlines()
    assert len(rows) - 1 == summary["cycles"] + 1, "the log: every cycle that ran, and the outputs at its end"


@pytest.mark.parametrize("drives", ["dbc", "canopen"])
def test_with_continue_the_controller_runs_on_held_values_and_warns(tmp_path, fmus, drives):
    rc, err, summary = stalled_pair(tmp_path, fmus, drives, "--on-sensor-loss", "continue", stalled="robot")
    held = summary["held_sensor_cycles"]
    assert rc == 0, err
    assert summary["cycles"] == round(DURATION / 0.01), summary
    assert held["policy"] == "continue" and held["stopped_by"] is None, held
    assert 20 <= held["longest"] <= held["total"] and held["late"] == 0, held
    assert "warning: the robot's sensor frames did not come for" in err, err


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-v"]))
