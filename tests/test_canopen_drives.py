"""The robot's motor drivers as CiA 402 drives (`can-bridge robot --drives canopen`), checked by an
independent CANopen master: python-canopen over python-can's udp_multicast bus, in a private
network namespace (as tests/test_udp_multicast.py). The robot runs the plant in lockstep: it steps
once per SYNC of python-canopen's SYNC producer.

What python-canopen does here, with our EDS as the dictionary: NMT (boot-up, operational,
stopped, reset node), SDO reads and writes with the abort cases (a segmented upload among them),
the PDO configuration read by SDO and a TPDO remapped by SDO (CiA 301's dynamic mapping, as
python-canopen's ``PdoMap.save`` does it), the CiA 402 state transitions through the controlword in
RPDO1 (its ``BaseNode402``), torque commands by RPDO, the actual values by TPDO, quick stop, the
watchdog's fault with its EMCY when the RPDOs stop, and the fault reset.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from netns import BRIDGE, quote, require_bridge_and_unshare, run_in_netns

REPO = Path(__file__).resolve().parents[1]

EDS = REPO / "can-bridge" / "eds" / "HexapodDrive.eds"
GROUP, PORT = "239.74.163.9", 43119

CLIENT = r"""
import json, sys, time
import canopen
from canopen.profiles.p402 import BaseNode402
net = canopen.Network()
interface, channel, eds, port, period, ready = sys.argv[1:7]
period = float(period)                 # the SYNC period, s (the emulated vcan guest is slow)
if interface == "udp_multicast":
    net.connect(interface=interface, channel=channel, port=int(port), receive_own_messages=False)
else:
    net.connect(interface=interface, channel=channel)
BaseNode402.TIMEOUT_SWITCH_STATE_SINGLE = max(0.4, 40 * period)
BaseNode402.TIMEOUT_SWITCH_STATE_FINAL = max(0.8, 80 * period)
BaseNode402.TIMEOUT_CHECK_TPDO = max(0.2, 20 * period)
# an SDO answer waits for the drive's next cycle, which the emulated guest may take long to run
canopen.sdo.SdoClient.RESPONSE_TIMEOUT = max(0.3, 20 * period)
node = canopen.RemoteNode(5, eds)      # leg 2 thigh
drive = BaseNode402(6, eds)            # leg 2 shank
net.add_node(node)
net.add_node(drive)
open(ready, "w").close()               # listening: the robot may start
out = {}
node.nmt.wait_for_bootup(30)           # the robot boots its drives once its FMU is ready
out["first_state"] = node.nmt.wait_for_heartbeat(3)
out["device_type"] = node.sdo[0x1000].raw
out["name"] = node.sdo[0x1008].raw
out["rpdo1_cob"] = node.sdo[0x1400][1].raw
out["max_torque"] = node.sdo[0x6072].raw
out["rated_torque"] = node.sdo[0x6076].raw
out["mode"] = node.sdo[0x6061].raw
out["cst_supported"] = drive.is_op_mode_supported("CYCLIC SYNCHRONOUS TORQUE")   # 0x6502
out["csp_supported"] = drive.is_op_mode_supported("CYCLIC SYNCHRONOUS POSITION")
out["abort_mode"] = None
try:
    drive.op_mode = "CYCLIC SYNCHRONOUS POSITION"   # python-canopen refuses it from 0x6502
except Exception as e:
    out["abort_mode"] = type(e).__name__
def abort(f):
    try:
        f()
    except canopen.SdoAbortedError as e:
        return e.code
    return None
out["abort_read_only"] = abort(lambda: setattr(node.sdo[0x6041], "raw", 1))
out["abort_no_object"] = abort(lambda: node.sdo.upload(0x2000, 0))
out["abort_no_sub"] = abort(lambda: node.sdo.upload(0x1018, 9))
out["abort_length"] = abort(lambda: node.sdo.download(0x6040, 0, b"\x01\x00\x00\x00"))
node.sdo[0x6040].raw = 6               # shutdown by SDO: processed at once
out["state_after_sdo_shutdown"] = node.sdo[0x6041].raw & 0x6F
node.sdo[0x6040].raw = 0
# dynamic PDO mapping (CiA 301) as python-canopen saves a map: node 5's TPDO1 carries the
# statusword and the velocity actual instead of its default objects
node.tpdo.read()
node.tpdo[1].clear()
node.tpdo[1].add_variable(0x6041)
node.tpdo[1].add_variable(0x606C)
node.tpdo[1].enabled = True
node.tpdo.save()
out["tpdo1_map"] = [node.sdo[0x1A00][s].raw for s in range(node.sdo[0x1A00][0].raw + 1)]
out["abort_map_while_valid"] = abort(lambda: setattr(node.sdo[0x1A00][1], "raw", 0x60770010))
node.sdo[0x1800][1].raw = 0xC0000185   # invalid, to try a mapping that is refused
node.sdo[0x1A00][0].raw = 0
out["abort_not_mappable"] = abort(lambda: setattr(node.sdo[0x1A00][1], "raw", 0x60720010))
out["abort_too_long"] = abort(lambda: setattr(node.sdo[0x1A00][0], "raw", 9))
node.sdo[0x1A00][0].raw = 2
node.sdo[0x1800][1].raw = 0x40000185

# CiA 402 through PDOs: python-canopen reads the PDO configuration by SDO, then SYNC every 10 ms
drive.setup_402_state_machine()
net.sync.start(period)
net.nmt.state = "OPERATIONAL"          # broadcast: every drive
time.sleep(0.2)
out["operational"] = node.nmt.wait_for_heartbeat(3)
rpdo = drive.rpdo[1]
rpdo["Target torque"].raw = 0
rpdo.start(period / 2)                 # the RPDO twice per SYNC period: each period has one
out["states"] = []
for target in ("READY TO SWITCH ON", "SWITCHED ON", "OPERATION ENABLED"):
    drive.state = target
    out["states"].append(drive.state)
rpdo["Target torque"].raw = 250        # 250 per mille of 10 A
rpdo.update()
tpdo1, tpdo2 = drive.tpdo[1], drive.tpdo[2]
for _ in range(30):                    # 30 cycles (a TPDO1 per SYNC), however slow the bus's host
    tpdo1.wait_for_reception(max(1, 20 * period))
out["torque_actual"] = tpdo1["Torque actual value"].raw
out["position_actual"] = tpdo1["Position actual value"].raw
node.tpdo[1].wait_for_reception(max(1, 20 * period))   # the remapped TPDO1 of node 5
out["remapped_tpdo1"] = [len(node.tpdo[1].data), node.tpdo[1]["Statusword"].raw & 0x6F,
                         node.tpdo[1]["Velocity actual value"].raw]
tpdo2.wait_for_reception(40 * period)  # every tenth SYNC
out["current_actual"] = tpdo2["Current actual value"].raw
drive.state = "QUICK STOP ACTIVE"
time.sleep(10 * period)
tpdo1.wait_for_reception(1)
out["quick_stop_torque"] = tpdo1["Torque actual value"].raw
drive.state = "OPERATION ENABLED"
out["after_quick_stop"] = drive.state
# the RPDOs stop: after two SYNC periods the drive faults with an EMCY
drive.emcy.reset()
rpdo.stop()
emcy = drive.emcy.wait(0x8250, max(2, 100 * period))
out["emcy"] = None if emcy is None else [emcy.code, emcy.register]
time.sleep(10 * period)
drive.check_statusword()
out["fault_state"] = drive.state
tpdo1.wait_for_reception(1)
out["fault_torque"] = tpdo1["Torque actual value"].raw
rpdo.start(period / 2)
drive.reset_from_fault()
out["after_reset_from_fault"] = drive.state
out["other_drive_state"] = node.sdo[0x6041].raw & 0x6F   # never enabled: switch on disabled
net.nmt.state = "STOPPED"
time.sleep(0.3)
out["stopped"] = node.nmt.wait_for_heartbeat(3)
rpdo.stop()
net.sync.stop()
answers = []
def on_answer(cob, data, ts):
    answers.append(bytes(data))
net.subscribe(0x585, on_answer)
net.send_message(0x605, bytes([0x40, 0x00, 0x10, 0, 0, 0, 0, 0]))  # python-canopen's client would retry forever
time.sleep(0.5)
out["sdo_when_stopped"] = "answered" if answers else "no answer"
net.unsubscribe(0x585, on_answer)
node.nmt.send_command(0x81)  # reset node: boot-up, pre-operational, defaults
time.sleep(0.3)
out["after_reset"] = node.nmt.wait_for_heartbeat(3)
net.disconnect()
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def session(tmp_path_factory, fmus):
    require_bridge_and_unshare()
    out = tmp_path_factory.mktemp("canopen")
    (out / "client.py").write_text(CLIENT)
    robot = [
        str(BRIDGE), "robot", "--drives", "canopen", "--fmu", str(fmus["plant"]),
        "--bus", f"udp_multicast:{GROUP}:{PORT}", "--mode", "lockstep", "--duration", "600", "--timeout", "60",
        "--set", "terrain.bump.enabled=false", "--log", str(out / "robot.csv"), "--summary", str(out / "robot.json"),
    ]  # fmt: skip
    # the master listens first (it waits for the boot-up messages); the robot ends by SIGTERM
    # (log and summary written) when the master is done, whatever the master's exit status
    script = (
        f"{quote([sys.executable, str(out / 'client.py'), 'udp_multicast', GROUP, str(EDS), str(PORT), '0.01', str(out / 'ready')])} & c=$!; "
        f"while [ ! -e {out}/ready ] && kill -0 $c 2>/dev/null; do sleep 0.1; done; "
        f"{quote(robot)} 2> {out}/robot.err & r=$!; "
        "wait $c; rc=$?; kill -TERM $r; wait $r || rc=1; exit $rc"
    )
    p = run_in_netns(script, timeout=180)
    err = (out / "robot.err").read_text() if (out / "robot.err").exists() else ""
    assert p.returncode == 0, f"{p.stdout}\n{p.stderr}\n{err}"
    return {
        "client": json.loads(p.stdout.strip().splitlines()[-1]),
        "summary": json.loads((out / "robot.json").read_text()),
        "err": err,
    }


def check_nmt_and_sdo(out):
    assert out["first_state"] == "PRE-OPERATIONAL"
    assert out["device_type"] == 0x00020192
    assert out["name"] == "hexapod-fmu drive"  # a segmented upload
    assert out["rpdo1_cob"] == 0x205
    assert (out["max_torque"], out["rated_torque"], out["mode"]) == (1000, 10000, 10)
    # 0x6502 says cyclic synchronous torque only, and python-canopen's BaseNode402 reads it
    assert (out["cst_supported"], out["csp_supported"], out["abort_mode"]) == (True, False, "TypeError")
    assert (out["abort_read_only"], out["abort_no_object"], out["abort_no_sub"], out["abort_length"]) == (
        0x06010002,
        0x06020000,
        0x06090011,
        0x06070010,
    )
    assert out["state_after_sdo_shutdown"] == 0x21  # ready to switch on
    # python-canopen's PdoMap.save (CiA 301's procedure) remapped TPDO1; what breaks the rules
    # is refused with CiA 301's abort codes
    assert out["tpdo1_map"] == [2, 0x60410010, 0x606C0020]
    assert (out["abort_map_while_valid"], out["abort_not_mappable"], out["abort_too_long"]) == (
        0x06010000,
        0x06040041,
        0x06040042,
    )
    assert (out["operational"], out["stopped"]) == ("OPERATIONAL", "STOPPED")
    assert out["sdo_when_stopped"] == "no answer"
    assert out["after_reset"] == "PRE-OPERATIONAL"


def check_cia402_through_pdos(out):
    assert out["states"] == ["READY TO SWITCH ON", "SWITCHED ON", "OPERATION ENABLED"]
    # 250 per mille of the rated torque = 2.5 A: within the 10 A limit, applied as it is
    assert out["torque_actual"] == 250 and out["current_actual"] == 250
    # leg 2's shank, driven by 2.5 A for about 30 cycles of 10 ms, has turned by some 0.04 rad
    # (Eq. 1; 0.01 rad = 1000 after 15 cycles): far from its initial 0 in 1e-5 rad
    assert abs(out["position_actual"]) > 1000
    assert out["quick_stop_torque"] == 0 and out["after_quick_stop"] == "OPERATION ENABLED"
    assert out["other_drive_state"] == 0x40  # switch on disabled: never enabled
    # node 5's TPDO1 in its new mapping: 6 bytes, statusword (switch on disabled) and velocity
    # actual, decoded by python-canopen from the map it saved
    length, state, velocity = out["remapped_tpdo1"]
    assert (length, state) == (6, 0x40) and isinstance(velocity, int)


def check_fault_and_reset(out, s):
    assert out["emcy"] == [0x8250, 0x11]  # RPDO timeout; error register: generic + communication
    assert out["fault_state"] == "FAULT" and out["fault_torque"] == 0
    assert out["after_reset_from_fault"] == "OPERATION ENABLED"
    assert s["canopen"]["syncs"] > 50 and s["canopen"]["emergencies"] >= 2
    assert s["watchdog_fault_periods"] >= 1


# the checks, shared with the same session on a real vcan bus (tests/vcan/test_bridge_vcan.py)


def test_nmt_and_sdo_with_the_abort_cases(session):
    check_nmt_and_sdo(session["client"])


def test_cia402_transitions_torque_and_actual_values_through_pdos(session):
    check_cia402_through_pdos(session["client"])


def test_missing_rpdos_fault_the_drive_with_an_emcy_and_a_fault_reset_recovers(session):
    check_fault_and_reset(session["client"], session["summary"])
