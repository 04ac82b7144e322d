"""can-bridge's command line on the host (no CAN needed): bus load, the frame table the README
shows, and the one-line errors for bad input. The bus itself is tested in tests/vcan."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BRIDGE = REPO / "target" / "release" / "can-bridge"


@pytest.fixture(scope="module")
def bridge() -> Path:
    if not BRIDGE.is_file():
        pytest.fail(f"{BRIDGE} is missing: `cargo build --release -p can-bridge` (make test does)", pytrace=False)
    return BRIDGE


ROBOT_TOML = REPO / "can-bridge" / "mappings" / "robot.toml"


def run(bridge, *args):
    return subprocess.run([str(bridge), *args], capture_output=True, text=True, timeout=120)


def readme_block(name: str) -> str:
    text = (REPO / "README.md").read_text()
    m = re.search(f"<!-- {name}:begin -->\n(.*?)\n<!-- {name}:end -->", text, re.S)
    assert m, f"README has no {name} block"
    return m.group(1)


def test_the_readme_frame_table_is_the_dbc(bridge):
    r = run(bridge, "frames")
    assert r.returncode == 0, r.stderr
    assert readme_block("frames") == r.stdout.strip(), "README frame table is stale: paste `can-bridge frames`"


def test_the_readme_bus_load_tables_are_current(bridge):
    classic, fd = run(bridge, "busload"), run(bridge, "busload", "--fd")
    co = run(bridge, "busload", "--drives", "canopen")
    assert classic.returncode == 0 and fd.returncode == 0 and co.returncode == 0
    assert readme_block("busload") == classic.stdout.strip() + "\n\n" + fd.stdout.strip()
    assert readme_block("busload-canopen") == co.stdout.strip()
    assert "bus load 25.7 %" in classic.stdout and "bus load 36.7 %" in fd.stdout
    # 18 drives at 10 ms: RPDO1 and TPDO1 each period, TPDO2 and the heartbeats a tenth of it
    assert "79 frames per period" in co.stdout and "bus load 53.4 %" in co.stdout
    assert "above 50 %" in co.stderr


def test_busload_refuses_above_100_and_warns_above_50_percent(bridge):
    r = run(bridge, "busload", "--period", "0.001")
    assert r.returncode == 1 and "exceeds 100 %" in r.stderr
    r = run(bridge, "busload", "--fd", "--data-bitrate", "2000000")
    assert r.returncode == 0 and "above 50 %" in r.stderr


def test_bad_input_gives_one_line_and_a_non_zero_exit(bridge, tmp_path, controller_fmu):
    cases = [
        (["robot", "--fmu", str(tmp_path / "nope.fmu"), "--bus", "vcan0"], "cannot read FMU"),
        (["controller", "--fmu", str(controller_fmu), "--bus", "vcan0", "--period", "0.001"], "refusing to start"),
        (
            ["controller", "--fmu", str(controller_fmu), "--bus", "vcan0", "--set", "control.bogus=1"],
            "no variable 'control.bogus'",
        ),
        (
            ["controller", "--fmu", str(controller_fmu), "--bus", "vcan0", "--set", "control.period=0.02"],
            "contradicts the bridge period",
        ),
        (["gateway", "--fmu", str(controller_fmu), "--bus", "vcan0"], "needs --mapping"),
        (["decode", "--bus", "vcan0"], "vcan0"),  # no CAN in this kernel (or no vcan0)
        (
            ["robot", "--fmu", str(controller_fmu), "--bus", "vcan0", "--drives", "canopen", "--fd"],
            "do not go together",
        ),
        (
            [
                "robot",
                "--fmu",
                str(controller_fmu),
                "--bus",
                "vcan0",
                "--drives",
                "canopen",
                "--mapping",
                str(ROBOT_TOML),
            ],
            "no CANopen [drives] but --drives is canopen",
        ),
        (["busload", "--fd", "--drives", "canopen"], "do not go together"),
        (
            ["robot", "--fmu", str(controller_fmu), "--bus", "vcan0", "--on-drive-fault", "reset"],
            "--on-drive-fault is the controller's",
        ),
    ]
    for args, expected in cases:
        r = run(bridge, *args)
        assert r.returncode == 1, (args, r.stderr)
        assert expected in r.stderr and r.stderr.count("\n") == 1, (args, r.stderr)
    (tmp_path / "m.toml").write_text(
        'node = "Controller"\nrole = "controller"\n[[rx]]\nsignal = "pitchh"\nvariable = "body.pitch"\n'
        '[[rx]]\nsignal = "roll"\nvariable = "body.rolll"\n'
    )
    r = run(bridge, "gateway", "--fmu", str(controller_fmu), "--bus", "vcan0", "--mapping", str(tmp_path / "m.toml"))
    assert r.returncode == 1 and "unknown signal 'pitchh'" in r.stderr and "no variable 'body.rolll'" in r.stderr
    assert r.stderr.count("\n") == 1, r.stderr


def resolved(bridge, role, *args):
    r = run(bridge, "mapping", role, "--json", *args)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


@pytest.mark.parametrize("drives", ["dbc", "canopen"])
def test_the_bridge_pair_carries_exactly_the_master_s_connections(bridge, plant_fmu, controller_fmu, drives):
    """`can-bridge mapping` is the one expansion of the mapping files (hexapod_cosim.canbus reads
    it). Checked against the FMUs, the robot's sent signals received by the controller and the
    controller's sent signals received by the robot form the same 48 connections as the master's
    table: the bridge and the direct co-simulation wire the same variables, with either drive
    protocol (with CANopen drives the PDO objects are links too)."""
    from hexapod_cosim.connections import load_table

    m = {
        "controller": resolved(bridge, "controller", "--fmu", str(controller_fmu), "--drives", drives),
        "robot": resolved(bridge, "robot", "--fmu", str(plant_fmu), "--drives", drives),
    }
    roles = {"controller": "controller", "robot": "plant"}
    pair = set()
    for sender, receiver in (("robot", "controller"), ("controller", "robot")):
        sent = {(x["message"], x["signal"]): x["variable"] for x in m[sender]["tx"]}
        for x in m[receiver]["rx"]:
            source = sent[(x["message"], x["signal"])]
            pair.add((f"{roles[sender]}.{source}", f"{roles[receiver]}.{x['variable']}"))
    master = {(c.source, c.destination) for c in load_table()}
    assert pair == master and len(pair) == 48
    assert m["robot"]["driver"]["current_limit"] > 0 and m["controller"]["driver"] is None
    assert all(x["factor"] > 0 and x["min"] < x["max"] for r in m.values() for x in r["rx"] + r["tx"])


def test_the_mapping_command_refuses_what_it_cannot_resolve(bridge, tmp_path, controller_fmu):
    r = run(bridge, "mapping", "gateway")
    assert r.returncode == 1 and "needs --mapping" in r.stderr
    bad = tmp_path / "m.toml"
    bad.write_text('node = "Controller"\nrole = "controller"\n[[rx]]\nsignal = "pitch"\nvariable = "body.pitchh"\n')
    r = run(bridge, "mapping", "controller", "--mapping", str(bad), "--fmu", str(controller_fmu))
    assert r.returncode == 1 and "no variable 'body.pitchh'" in r.stderr and "nothing fills it" in r.stderr
    r = run(bridge, "mapping", "controller", "--mapping", str(bad))  # names unchecked without --fmu
    assert r.returncode == 1 and "body.pitchh" not in r.stderr and "nothing fills it" in r.stderr


@pytest.mark.parametrize("args", [["frames"], ["mapping", "robot"], ["busload"]])
def test_a_closed_stdout_ends_the_command_quietly(bridge, args):
    """`can-bridge frames | head -1`: the command ends as a Unix filter does when its reader
    goes away (SIGPIPE), with no panic message and not with Rust's panic status 101. The pipe's
    read end is closed before the command starts, so its first write finds no reader."""
    import os
    import signal

    read, write = os.pipe()
    os.close(read)
    try:
        p = subprocess.run([str(bridge), *args], stdout=write, stderr=subprocess.PIPE, timeout=30)
    finally:
        os.close(write)
    err = p.stderr.decode()
    assert p.returncode == -signal.SIGPIPE and "panicked" not in err, (p.returncode, err)
