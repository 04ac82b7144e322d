"""`can-bridge controller --on-drive-fault` through the command line, in real time over python-can's
udp_multicast bus (a private network namespace, as ``tests/test_udp_multicast.py``).

The fault is injected as a host stall: the controller process is stopped (SIGSTOP) for 0.3 s
mid-run, 30 of its 10 ms periods, so the robot's drives see no command for far longer than their
watchdog's 2 periods and latch a fault. Criteria (written before the first run): with the
default policy (`stop`) the controller exits 1 with one line on standard error that names the
fault, and its summary and log are written all the same; with `reset` it runs to its end, exits
0, and every fault it counted was acknowledged and recovered from. Both drive protocols.
"""

from __future__ import annotations

import json
import sys

import pytest
from netns import BRIDGE, quote, require_bridge_and_unshare, run_in_netns

#: The controller's run and when (s after its start) it is stopped, and for how long.
DURATION, STALL_AT, STALL = 4.0, 2.0, 0.3
CTRL = ["--set", "control.mode=3", "--set", "gait.cycles=1"]


def stalled_pair(tmp_path, fmus, drives, *policy):
    """The pair in real time with the controller stalled once; returns its exit code, its
    standard error and its summary."""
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
    script = (
        f"{quote(robot)} 2> {tmp_path}/robot.err & r=$!; "
        f"{quote(ctrl)} 2> {tmp_path}/controller.err & c=$!; "
        f"sleep {STALL_AT}; kill -STOP $c; sleep {STALL}; kill -CONT $c; "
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
    rc, err, summary = stalled_pair(tmp_path, fmus, drives, "--on-drive-fault", "reset")
    faults = summary["drive_faults"]
    assert rc == 0, err
    assert summary["cycles"] == round(DURATION / 0.01), summary
    assert faults["policy"] == "reset" and faults["faults"] >= 1, faults
    assert faults["acknowledged"] == faults["faults"] == faults["recovered"], faults
    assert "acknowledging it (--on-drive-fault reset)" in err and "recovered at cycle" in err, err


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-v"]))
