"""The drives as CANopen nodes (issue 14 §3, in progress: NMT slave, heartbeat producer and SDO
server; no PDOs yet), checked by an independent CANopen master: python-canopen over python-can's
udp_multicast bus, in a private network namespace (as tests/test_udp_multicast.py)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BRIDGE = REPO / "target" / "release" / "can-bridge"
EDS = REPO / "can-bridge" / "eds" / "HexapodDrive.eds"
GROUP, PORT = "239.74.163.9", 43119

CLIENT = r"""
import json, sys, time
import canopen
net = canopen.Network()
net.connect(interface="udp_multicast", channel=sys.argv[1], port=int(sys.argv[2]), receive_own_messages=False)
node = canopen.RemoteNode(5, sys.argv[3])
net.add_node(node)
out = {}
out["first_state"] = node.nmt.wait_for_heartbeat(3)
out["device_type"] = node.sdo[0x1000].raw
out["name"] = node.sdo[0x1008].raw
out["rpdo1_cob"] = node.sdo[0x1400][1].raw
node.sdo[0x6040].raw = 6
out["controlword"] = node.sdo[0x6040].raw
def abort(f):
    try:
        f()
    except canopen.SdoAbortedError as e:
        return e.code
    return None
out["abort_read_only"] = abort(lambda: setattr(node.sdo[0x6041], "raw", 1))
out["abort_no_object"] = abort(lambda: node.sdo.upload(0x2000, 0))
out["abort_no_sub"] = abort(lambda: node.sdo.upload(0x1018, 9))
node.nmt.state = "OPERATIONAL"
time.sleep(0.3)
out["operational"] = node.nmt.wait_for_heartbeat(3)
node.nmt.state = "STOPPED"
time.sleep(0.3)
out["stopped"] = node.nmt.wait_for_heartbeat(3)
# a raw upload request of 0x1000 (python-canopen's client retries without end here)
answers = []
def on_answer(cob, data, ts):
    answers.append(bytes(data))
net.subscribe(0x585, on_answer)
net.send_message(0x605, bytes([0x40, 0x00, 0x10, 0, 0, 0, 0, 0]))
time.sleep(0.5)
out["sdo_when_stopped"] = "answered" if answers else "no answer"
net.unsubscribe(0x585, on_answer)
node.nmt.send_command(0x81)  # reset node: boot-up, pre-operational, defaults
time.sleep(0.3)
out["after_reset"] = node.nmt.wait_for_heartbeat(3)
out["controlword_after_reset"] = node.sdo[0x6040].raw
net.disconnect()
print(json.dumps(out))
"""


def test_python_canopen_drives_the_nodes_nmt_heartbeat_and_sdo(tmp_path):
    if not BRIDGE.is_file():
        pytest.fail(f"{BRIDGE} is missing: `cargo build --release -p can-bridge` (make test does)", pytrace=False)
    if shutil.which("unshare") is None:
        pytest.fail("unshare (util-linux) is needed for a private network namespace", pytrace=False)
    (tmp_path / "client.py").write_text(CLIENT)
    drives = [str(BRIDGE), "drives", "--bus", f"udp_multicast:{GROUP}:{PORT}", "--nodes", "4-6", "--duration", "30"]
    q = lambda args: " ".join(f"'{a}'" for a in args)  # noqa: E731
    script = (
        "set -e; ip link set lo up; ip route add 224.0.0.0/4 dev lo; "
        f"{q(drives)} 2> {tmp_path}/drives.err & d=$!; sleep 0.5; "
        f"{q([sys.executable, str(tmp_path / 'client.py'), GROUP, str(PORT), str(EDS)])}; kill $d; wait $d || true"
    )
    p = subprocess.run(["unshare", "--net", "sh", "-c", script], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, f"{p.stdout}\n{p.stderr}\n{(tmp_path / 'drives.err').read_text()}"
    out = json.loads(p.stdout.strip().splitlines()[-1])
    assert out["first_state"] == "PRE-OPERATIONAL"
    assert out["device_type"] == 0x00020192
    assert out["name"] == "hexapod-fmu drive"  # a segmented upload
    assert out["rpdo1_cob"] == 0x205
    assert out["controlword"] == 6
    assert (out["abort_read_only"], out["abort_no_object"], out["abort_no_sub"]) == (0x06010002, 0x06020000, 0x06090011)
    assert (out["operational"], out["stopped"]) == ("OPERATIONAL", "STOPPED")
    assert out["sdo_when_stopped"] == "no answer"
    assert out["after_reset"] == "PRE-OPERATIONAL" and out["controlword_after_reset"] == 0
