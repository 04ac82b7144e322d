"""The controller role as the CANopen master (`can-bridge controller --drives canopen`) against 18
drives played by python-canopen's ``LocalNode`` (its NMT slave, SDO server and PDO maps built from
our EDS) over python-can's udp_multicast bus, in a private network namespace.

python-canopen has no CiA 402 drive and no SYNC-triggered TPDOs for a local node, so the script
below adds the least that a drive needs: the statusword that answers a controlword, the boot-up
message after a reset, and TPDO1 sent on each SYNC. What is independent is the rest: the SDO
server that answers our master's requests, and the PDO maps that decode our RPDOs and encode the
TPDOs our master decodes.

The controller starts its clock only once the robot's sensor frames have come (a controller does
not run its control law on no sensors), so the script also plays the robot's six CO_ sensor
messages every 10 ms from its start: zeros (robot_cycle counting), with the DBC's E2E counter and
checksum computed by ``tests/vcan/canhelp.py`` (independent of the Rust code), sent by a thread
of their own as a sensor board would.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from netns import BRIDGE, quote, require_bridge_and_unshare, run_in_netns

REPO = Path(__file__).resolve().parents[1]

EDS = REPO / "can-bridge" / "eds" / "HexapodDrive.eds"
GROUP, PORT = "239.74.163.11", 43121
sys.path.insert(0, str(REPO / "tests" / "vcan"))
DURATION = 2.0

DRIVES = r"""
import json, struct, sys, threading, time
import canopen, cantools
group, port, eds, ready, out_path, dbc, helpers = sys.argv[1:8]
sys.path.insert(0, helpers)
from canhelp import message_crc
net = canopen.Network()
net.connect(interface="udp_multicast", channel=group, port=int(port), receive_own_messages=False)
CO = sorted((m for m in cantools.database.load_file(dbc).messages if m.name.startswith("CO_")),
            key=lambda m: m.name != "CO_SensorSync")  # the cycle's carrier first
done = threading.Event()

def sensors():
    k, t = 0, time.monotonic()
    while not done.is_set():
        for m in CO:
            v = {s.name: 0 for s in m.signals}
            v["Counter"] = k & 0xF
            if "robot_cycle" in v:
                v["robot_cycle"] = k
            v["CRC"] = message_crc(m, m.encode(v), k)
            net.send_message(m.frame_id, m.encode(v))
        k, t = k + 1, t + 0.01
        time.sleep(max(0.0, t - time.monotonic()))

threading.Thread(target=sensors, daemon=True).start()
SW = {0x06: 0x21, 0x07: 0x23, 0x0F: 0x27}  # the CiA 402 state each controlword leads to
log = {"sdo": {}, "nmt": [], "syncs": [], "rpdo": {}}
last_sync = [time.time()]
lock = threading.Lock()
nodes = {}
for nid in range(1, 19):
    node = canopen.LocalNode(nid, eds)
    net.add_node(node)
    def on_write(index, subindex, od, data, nid=nid, node=node):
        with lock:
            log["sdo"].setdefault(str(nid), []).append([index, subindex, int.from_bytes(data, "little")])
        if index == 0x6040:
            cw = int.from_bytes(data, "little")
            if cw in SW:
                node.data_store.setdefault(0x6041, {})[0] = struct.pack("<H", SW[cw])
    node.add_write_callback(on_write)
    node.data_store.setdefault(0x6041, {})[0] = struct.pack("<H", 0x40)  # switch on disabled
    node.data_store.setdefault(0x6064, {})[0] = struct.pack("<i", 1000 * nid)  # position actual
    node.tpdo.read(from_od=True)
    node.rpdo.read(from_od=True)
    def on_rpdo(pdo, nid=nid):
        with lock:
            log["rpdo"].setdefault(str(nid), []).append([pdo["Controlword"].raw, pdo["Target torque"].raw])
    node.rpdo[1].add_callback(on_rpdo)
    nodes[nid] = node

def boot_ups():
    for nid in nodes:
        net.send_message(0x700 + nid, [0])

def on_nmt(cob, data, ts):
    with lock:
        log["nmt"].append(list(data))
    if data[0] in (0x81, 0x82):  # reset: the drives boot again
        boot_ups()

def on_sync(cob, data, ts):
    last_sync[0] = time.time()
    with lock:
        log["syncs"].append(data[0] if data else None)
    for nid, node in nodes.items():
        if node.nmt.state != "OPERATIONAL":
            continue
        t = node.tpdo[1]
        t["Statusword"].raw = struct.unpack("<H", node.data_store[0x6041][0])[0]
        t["Position actual value"].raw = 1000 * nid
        t["Torque actual value"].raw = 0
        t.transmit()

net.subscribe(0x000, on_nmt)
net.subscribe(0x080, on_sync)
boot_ups()  # power-on
open(ready, "w").close()
t0 = time.time()
while time.time() - last_sync[0] < 1.5 or (not log["syncs"] and time.time() - t0 < 60):
    time.sleep(0.1)
done.set()
time.sleep(0.05)
net.disconnect()
json.dump(log, open(out_path, "w"))
"""


@pytest.fixture(scope="module")
def run(tmp_path_factory, fmus):
    require_bridge_and_unshare()
    out = tmp_path_factory.mktemp("master")
    (out / "drives.py").write_text(DRIVES)
    ctrl = [
        str(BRIDGE), "controller", "--drives", "canopen", "--fmu", str(fmus["controller"]),
        "--bus", f"udp_multicast:{GROUP}:{PORT}", "--mode", "realtime", "--duration", str(DURATION),
        "--log", str(out / "controller.csv"), "--summary", str(out / "controller.json"),
        "--on-sensor-loss", "continue",  # a Python thread's 10 ms is not the subject here
    ]  # fmt: skip
    drives = [
        sys.executable,
        str(out / "drives.py"),
        GROUP,
        str(PORT),
        str(EDS),
        str(out / "ready"),
        str(out / "log.json"),
        str(REPO / "can-bridge" / "hexapod.dbc"),
        str(REPO / "tests" / "vcan"),
    ]
    script = (
        f"{quote(drives)} & d=$!; "
        f"while [ ! -e {out}/ready ] && kill -0 $d 2>/dev/null; do sleep 0.1; done; "
        f"{quote(ctrl)} 2> {out}/controller.err; rc=$?; wait $d || rc=1; exit $rc"
    )
    p = run_in_netns(script, timeout=180)
    err = (out / "controller.err").read_text() if (out / "controller.err").exists() else ""
    assert p.returncode == 0, f"{p.stdout}\n{p.stderr}\n{err}"
    from canhelp import read_log

    return {
        "log": json.loads((out / "log.json").read_text()),
        "ctrl": read_log(out / "controller.csv"),
        "summary": json.loads((out / "controller.json").read_text()),
    }


def test_the_master_starts_every_drive_by_nmt_and_sdo(run):
    log = run["log"]
    # a reset of communication (answered by boot-ups), then the start of all nodes
    # and, at the controller's end, the stop of all nodes
    assert log["nmt"][0] == [0x82, 0] and log["nmt"][-2:] == [[0x01, 0], [0x02, 0]]
    for nid in range(1, 19):
        # python-canopen's SDO server took: the SYNC counter, the mode, RPDO1's and TPDO1's
        # mappings by CiA 301's procedure (invalid, count 0, entries, count, valid), the enable
        # sequence
        rpdo, tpdo = 0x200 + nid, 0x180 + nid
        assert log["sdo"][str(nid)] == [
            [0x1019, 0, 240],
            [0x6060, 0, 10],
            [0x1400, 1, 0x80000000 | rpdo],
            [0x1600, 0, 0],
            [0x1600, 1, 0x60400010],
            [0x1600, 2, 0x60710010],
            [0x1600, 0, 2],
            [0x1400, 1, rpdo],
            [0x1800, 1, 0x80000000 | tpdo],
            [0x1A00, 0, 0],
            [0x1A00, 1, 0x60410010],
            [0x1A00, 2, 0x60640020],
            [0x1A00, 3, 0x60770010],
            [0x1A00, 0, 3],
            [0x1800, 1, tpdo],
            [0x6040, 0, 6],
            [0x6040, 0, 7],
            [0x6040, 0, 15],
        ]
    # the writes above, the transmission types and the statuswords read, and the position
    # actual (the first cycle's angles: its step comes before the first SYNC's TPDO1s)
    assert run["summary"]["canopen"]["sdo_requests"] == 18 * (18 + 2 + 3 + 1)


def test_each_cycle_is_the_rpdos_then_a_counted_sync(run):
    syncs = run["log"]["syncs"]
    cycles = run["summary"]["cycles"]
    assert cycles == round(DURATION / 0.01)
    assert syncs == [k % 240 + 1 for k in range(len(syncs))] and len(syncs) >= cycles - 1
    # python-canopen's RPDO map decodes ours: controlword enable operation, and as target torque
    # the controller's current commands in 10 mA, in the order the controller computed them;
    # the last RPDO, at the controller's end, shuts the drive down (controlword 0x06) at 0 A
    currents = run["ctrl"]["leg[1].thigh.current"]
    for nid in (1, 2, 18):
        rpdo = run["log"]["rpdo"][str(nid)]
        assert {cw for cw, _ in rpdo[:-1]} == {0x0F} and rpdo[-1] == [0x06, 0], rpdo[-3:]
        assert len(rpdo) == len(syncs)
    targets = [t for _, t in run["log"]["rpdo"]["2"][:-1]]
    expected = [int(np.sign(c) * np.floor(abs(c) / 0.01 + 0.5)) for c in currents[1 : 1 + len(targets)]]
    assert targets == expected


def test_the_master_decodes_the_tpdos_of_python_canopen(run):
    # TPDO1 position actual 1000 * node ID increments of 1e-5 rad: node n's joint at n * 0.01 rad
    names = [f"leg[{i}].{j}.angle" for i in range(1, 7) for j in ("rotating", "thigh", "shank")]
    for nid, name in enumerate(names, start=1):
        assert run["ctrl"][name][-2] == pytest.approx(nid * 0.01, abs=1e-12), name
        # the first cycle, before any TPDO1, steps on the position read by SDO at the start
        assert run["ctrl"][name][0] == pytest.approx(nid * 0.01, abs=1e-12), name
    s = run["summary"]["canopen"]
    assert s["fault_statuswords"] == 0 and s["bad_pdo_length"] == 0
