"""The bridge pair over python-can's udp_multicast bus, natively on this host (no SocketCAN).

Multicast between processes needs a route for 224.0.0.0/4; the test makes a private network
namespace for it (``unshare --net``, as root), so it sends nothing onto a real network. In it,
both roles run in lockstep for 20 s of walking with the plant's default physics step, and a
python-can ``udp_multicast`` client decodes frames with cantools. On the same CPU as the direct
co-simulation with the bus's quantisation, the two agree bit for bit (asserted: <= 1e-9).

Both drive protocols: the DBC protocol, and CANopen CiA 402 drives (``--drives canopen``), whose
run equals the direct co-simulation with the drive objects' quantisation (currents in 10 mA,
joint angles in 1e-5 rad) as bit for bit: the two protocols' results differ by exactly their
quantisations and nothing else.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from netns import BRIDGE, quote, require_bridge_and_unshare, run_in_netns

REPO = Path(__file__).resolve().parents[1]

sys.path.insert(0, str(REPO / "tests" / "vcan"))

DURATION = 20.0
CTRL = {"control.mode": 3, "posture.Kt": 1.0, "gait.cycles": 4}
PLANT = {"terrain.bump.enabled": False}

LISTENER = r"""
import can, cantools, sys, time
db = cantools.database.load_file(sys.argv[1])
# a bus carries one layout: beside CANopen drives the CO_ messages (the others' identifiers are
# the drives' PDOs there)
canopen = sys.argv[3] == "canopen"
layout = {m.frame_id for m in db.messages if m.name.startswith("CO_") == canopen}
bus = can.Bus(interface="udp_multicast", channel="239.74.163.2", receive_own_messages=False)
ok = n = pdo = 0
t_end = time.time() + float(sys.argv[2])
last = time.time()
while time.time() < t_end and not (n and time.time() - last > 2.0):  # ends 2 s after the run
    m = bus.recv(0.2)
    if m is None:
        continue
    last = time.time()
    n += 1
    cob = m.arbitration_id
    if cob not in layout:  # a CANopen frame of the 18 drives (SYNC, PDO, NMT, SDO, heartbeat)?
        pdo += cob in (0x000, 0x080) or any(b + 1 <= cob <= b + 18 for b in (0x180, 0x200, 0x280, 0x580, 0x600, 0x700))
        continue
    d = db.decode_message(cob, m.data)
    ok += "CRC" in d and "Counter" in d
bus.shutdown()
print(n, ok, pdo)
"""


def sets(values):
    return [a for k, v in values.items() for a in ("--set", f"{k}={str(v).lower() if isinstance(v, bool) else v}")]


@pytest.fixture(scope="module", params=["dbc", "canopen"])
def pair(request, tmp_path_factory, fmus):
    drives = request.param
    require_bridge_and_unshare()
    out = tmp_path_factory.mktemp("udp")
    (out / "listen.py").write_text(LISTENER)
    common = ["--bus", "udp_multicast", "--mode", "lockstep", "--duration", str(DURATION), "--drives", drives]
    robot = [
        str(BRIDGE),
        "robot",
        "--fmu",
        str(fmus["plant"]),
        *common,
        "--log",
        str(out / "robot.csv"),
        "--summary",
        str(out / "robot.json"),
        *sets(PLANT),
    ]
    ctrl = [
        str(BRIDGE),
        "controller",
        "--fmu",
        str(fmus["controller"]),
        *common,
        "--log",
        str(out / "controller.csv"),
        "--summary",
        str(out / "controller.json"),
        *sets(CTRL),
    ]
    script = (
        "set -e; "
        f"{quote([sys.executable, str(out / 'listen.py'), str(REPO / 'can-bridge' / 'hexapod.dbc'), '30', drives])} > {out}/listen.txt & l=$!; "
        "sleep 1; "
        f"{quote(robot)} 2> {out}/robot.err & r=$!; "
        f"{quote(ctrl)} 2> {out}/controller.err; wait $r; wait $l"
    )
    p = run_in_netns(script, timeout=600)
    errs = "".join((out / f).read_text() for f in ("robot.err", "controller.err") if (out / f).exists())
    assert p.returncode == 0, f"{p.stderr}\n{errs}"
    from canhelp import read_log

    return {
        "robot": read_log(out / "robot.csv"),
        "controller": read_log(out / "controller.csv"),
        "rs": json.loads((out / "robot.json").read_text()),
        "cs": json.loads((out / "controller.json").read_text()),
        "listen": (out / "listen.txt").read_text(),
        "drives": drives,
    }


def test_the_pair_over_udp_multicast_equals_the_quantised_direct_cosimulation(pair, fmus):
    from hexapod_cosim.canbus import bus_quantization
    from hexapod_cosim.master import run_cosimulation

    assert pair["rs"]["cycles"] == pair["cs"]["cycles"] == round(DURATION / 0.01)
    ref = run_cosimulation(
        fmus,
        stop_time=DURATION,
        parameters={"controller": CTRL, "plant": PLANT},
        quantize=bus_quantization(drives=pair["drives"]),
        progress=False,
    ).data
    from canhelp import worst_difference

    worst, compared = worst_difference({"plant": pair["robot"], "controller": pair["controller"]}, ref)
    # 48 exchanged values; beside CANopen drives the robot logs the 18 joint rates it sends as
    # velocity actual too
    assert compared == (48 if pair["drives"] == "dbc" else 66) and worst <= 1e-9, (compared, worst)
    assert 0.15 < pair["robot"]["body.y"][-1] < 0.25


def test_a_python_can_udp_multicast_client_decodes_the_frames(pair):
    # UDP has no flow control: a slow Python reader may miss some of the ~38000 frames, but what
    # it gets is the bridge's wire format, decoded by cantools
    n, ok, pdo = map(int, pair["listen"].split())
    if pair["drives"] == "dbc":
        assert n > 1000 and ok == n and pdo == 0, pair["listen"]
    else:  # every frame is either a CO_ message of the DBC or a CANopen frame of the 18 drives
        assert n > 1000 and ok + pdo == n and 0 < ok < pdo, pair["listen"]
