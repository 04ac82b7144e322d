"""`--drives canopen` on a real SocketCAN bus (vcan0 in the QEMU guest): the pair in lockstep, the
frames as candump sees them, and python-canopen (interface socketcan) as the drives' master
against the robot role, with the checks of tests/test_canopen_drives.py."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time

import pytest
from canhelp import finish, read_log, start, worst_difference
from conftest import BUS, REPO
from test_bridge_vcan import ARTEFACTS, CTRL_SETS, PERIOD, PLANT_SETS, sets
from test_canopen_drives import CLIENT, EDS, check_cia402_through_pdos, check_fault_and_reset, check_nmt_and_sdo

DURATION = 5.0  # s: the emulated guest is slow; the host's udp_multicast test walks 20 s
CYCLES = round(DURATION / PERIOD)


def _dumped_all(log) -> bool:
    """Whether candump's log holds all CYCLES SYNCs and the 18 TPDO1s after the last one."""
    lines = log.read_text().split("\n")[:-1]  # the last piece may be half written
    cobs = [int(p[2].split("#")[0], 16) for p in map(str.split, lines) if len(p) == 3 and "#" in p[2]]
    syncs = [i for i, c in enumerate(cobs) if c == 0x080]
    return len(syncs) == CYCLES and len({c for c in cobs[syncs[-1] + 1 :] if 0x181 <= c <= 0x192}) == 18


def _decoded_all(jsonl) -> bool:
    """Whether decode's output holds 18 TPDO1s per cycle (complete lines only)."""
    lines = jsonl.read_text().split("\n")[:-1]  # the last piece may be half written
    return sum('"TPDO1"' in line for line in lines) >= 18 * CYCLES


@pytest.fixture(scope="module")
def co_walk(bridge, real_fmus):
    out = ARTEFACTS / "canopen-walk"
    out.mkdir(parents=True, exist_ok=True)
    # a 16 MiB receive buffer: the emulated guest's candump must not drop frames behind the bridges
    dump = subprocess.Popen(
        ["candump", "-L", "-r", str(16 << 20), BUS], stdout=open(out / "candump.log", "w"), stderr=subprocess.DEVNULL
    )
    decode = subprocess.Popen(
        [str(bridge), "decode", "--bus", BUS, "--drives", "canopen", "--json"],
        stdout=open(out / "decode.jsonl", "w"),
        stderr=subprocess.DEVNULL,
    )
    time.sleep(1.0)
    common = ["--mode", "lockstep", "--duration", str(DURATION), "--drives", "canopen"]
    robot = start(bridge, "robot", real_fmus["plant"], out, *common, *sets(PLANT_SETS))
    ctrl = start(bridge, "controller", real_fmus["controller"], out, *common, *sets(CTRL_SETS))
    rs, cs = finish(robot, out, "robot"), finish(ctrl, out, "controller")
    # the emulated guest's candump and decode lag behind the bus: stop them once each has
    # written the last cycle's 18 TPDO1s (or after 120 s; the tests then say what is missing)
    deadline = time.time() + 120
    while time.time() < deadline and not (_dumped_all(out / "candump.log") and _decoded_all(out / "decode.jsonl")):
        time.sleep(0.25)
    for p in (dump, decode):
        p.send_signal(signal.SIGINT)
        p.wait(30)
    frames = []
    for line in (out / "candump.log").read_text().splitlines():
        _, _, frame = line.split()
        cob, data = frame.split("#")
        frames.append((int(cob, 16), bytes.fromhex(data)))
    decoded = [json.loads(line) for line in (out / "decode.jsonl").read_text().splitlines() if line.strip()]
    return {
        "robot": read_log(out / "robot.csv"),
        "ctrl": read_log(out / "controller.csv"),
        "rs": rs,
        "cs": cs,
        "frames": frames,
        "decoded": decoded,
    }


def test_the_canopen_pair_over_vcan_equals_the_quantised_direct_cosimulation(co_walk, real_fmus):
    from hexapod_cosim.canbus import bus_quantization
    from hexapod_cosim.master import run_cosimulation

    assert co_walk["rs"]["cycles"] == co_walk["cs"]["cycles"] == CYCLES
    assert co_walk["rs"]["watchdog_fault_periods"] == 0 and co_walk["rs"]["canopen"]["emergencies"] == 0
    ref = run_cosimulation(
        real_fmus,
        stop_time=DURATION,
        parameters={"controller": CTRL_SETS, "plant": PLANT_SETS},
        quantize=bus_quantization(drives="canopen"),
        progress=False,
    ).data
    worst, compared = worst_difference({"plant": co_walk["robot"], "controller": co_walk["ctrl"]}, ref)
    assert compared == 66 and worst <= 1e-9, (compared, worst)


def test_candump_sees_the_cia402_cycle_on_the_bus(co_walk):
    # Criterion (CiA 301/402 as the EDS says): per cycle one SYNC whose counter is
    # (k mod 240) + 1, before it every drive's RPDO1 (controlword 0x000F, 4 bytes), after it
    # every drive's TPDO1 (8 bytes, statusword operation enabled); the drives' boot-ups and the
    # master's NMT start come first
    frames = co_walk["frames"]
    syncs = [i for i, (cob, _) in enumerate(frames) if cob == 0x080]
    assert [frames[i][1] for i in syncs] == [bytes([k % 240 + 1]) for k in range(CYCLES)]
    boot = [i for i, (cob, d) in enumerate(frames) if 0x701 <= cob <= 0x712 and d == b"\x00"]
    nmt_start = [i for i, f in enumerate(frames) if f == (0x000, b"\x01\x00")]
    assert len(boot) >= 18 and len(nmt_start) == 1 and max(boot) < nmt_start[0] < syncs[0]
    for k in (0, CYCLES // 2, CYCLES - 1):
        start_k = syncs[k - 1] if k else nmt_start[0]
        before = [(c, d) for c, d in frames[start_k + 1 : syncs[k]] if 0x201 <= c <= 0x212]
        assert sorted(c for c, _ in before) == list(range(0x201, 0x213)), k
        assert all(len(d) == 4 and d[:2] == b"\x0f\x00" for _, d in before), k
        end_k = syncs[k + 1] if k + 1 < len(syncs) else len(frames)
        after = [(c, d) for c, d in frames[syncs[k] + 1 : end_k] if 0x181 <= c <= 0x192]
        assert sorted(c for c, _ in after) == list(range(0x181, 0x193)), k
        assert all(len(d) == 8 and int.from_bytes(d[:2], "little") & 0x6F == 0x27 for _, d in after), k


def test_can_bridge_decode_reads_both_the_canopen_frames_and_the_co_messages(co_walk):
    d = co_walk["decoded"]
    syncs = [x["fields"]["counter"] for x in d if x.get("canopen") == "SYNC"]
    assert syncs == [k % 240 + 1 for k in range(CYCLES)]
    tpdo1 = [x["fields"] for x in d if x.get("canopen") == "TPDO1"]
    assert len(tpdo1) == 18 * CYCLES and all(t["state"] == "OperationEnabled" for t in tpdo1)
    co = [x for x in d if "message" in x]
    # every cycle's CO_ frames checked good; rejected only the robot's start-up repeats
    assert [x["cycle"] for x in co if x["message"] == "CO_SensorSync" and "cycle" in x] == list(range(CYCLES))
    assert {x["rejected"] for x in co if "rejected" in x} <= {"repeated_counter", "stale_counter"}
    assert {x["message"] for x in co} == {
        "CO_SensorSync", "CO_Posture", "CO_Ultrasonic", "CO_LaserRange", "CO_FootForce_A", "CO_FootForce_B",
    }  # fmt: skip
    assert not [x for x in d if x.get("unknown")], "no frame outside the two layouts"


def test_python_canopen_as_master_drives_the_robot_over_vcan(bridge, real_fmus, tmp_path):
    (tmp_path / "client.py").write_text(CLIENT)
    client = subprocess.Popen(
        # SYNC every 50 ms: the emulated guest steps the plant about in real time
        [sys.executable, str(tmp_path / "client.py"), "socketcan", BUS, str(EDS), "0", "0.05", str(tmp_path / "ready")],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.time() + 120  # the master listens first (its import is slow when emulated)
    while not (tmp_path / "ready").exists():
        assert client.poll() is None and time.time() < deadline, client.communicate()[1][-3000:]
        time.sleep(0.1)
    robot = start(
        bridge, "robot", real_fmus["plant"], tmp_path, "--drives", "canopen", "--mode", "lockstep",
        "--duration", "600", "--timeout", "120", *sets(PLANT_SETS),
    )  # fmt: skip
    try:
        stdout, stderr = client.communicate(timeout=600)
    finally:
        robot.send_signal(signal.SIGTERM)
    summary = finish(robot, tmp_path, "robot", timeout=120)
    assert client.returncode == 0, stderr[-3000:]
    out = json.loads(stdout.strip().splitlines()[-1])
    check_nmt_and_sdo(out)
    check_cia402_through_pdos(out)
    check_fault_and_reset(out, summary)
    assert REPO.is_dir()
