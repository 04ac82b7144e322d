"""The drives' EDS (CiA 306), generated from the one object dictionary
(can-bridge/src/canopen.rs), read by an independent CANopen stack: python-canopen's EDS import
(issue 14 §3, the first part: the dictionary; the node itself is not built yet)."""

from __future__ import annotations

from pathlib import Path

import canopen
import pytest
from canopen.objectdictionary import INTEGER8, INTEGER16, INTEGER32, UNSIGNED16, UNSIGNED32

EDS = Path(__file__).resolve().parents[1] / "can-bridge" / "eds" / "HexapodDrive.eds"
NODE = 7  # any node ID: the COB-IDs are written as $NODEID+...


@pytest.fixture(scope="module")
def od():
    return canopen.import_od(str(EDS), node_id=NODE)


def test_the_identity_and_the_drive_profile(od):
    assert od[0x1000].default == 0x00020192  # CiA 402, servo drive
    assert od[0x1017].default == 100  # heartbeat producer, ms
    assert [od[0x1018][s].default for s in (2, 3)] == [0x402, 0x00010000]
    assert od[0x6060].data_type == INTEGER8 and od[0x6060].default == 10  # cyclic synchronous torque


@pytest.mark.parametrize(
    ("index", "data_type", "writable"),
    [
        (0x6040, UNSIGNED16, True),  # controlword
        (0x6041, UNSIGNED16, False),  # statusword
        (0x6071, INTEGER16, True),  # target torque, per mille of the rated torque
        (0x6064, INTEGER32, False),  # position actual
        (0x606C, INTEGER32, False),  # velocity actual
        (0x6077, INTEGER16, False),  # torque actual
        (0x6078, INTEGER16, False),  # current actual
    ],
)
def test_the_drive_objects_are_mappable_with_their_types(od, index, data_type, writable):
    var = od[index]
    assert var.data_type == data_type and var.pdo_mappable
    assert var.writable == writable and var.readable


def test_the_rated_torque_is_kt_times_the_driver_limit(od):
    assert od[0x6075].data_type == UNSIGNED32 and od[0x6075].default == 10_000  # mA
    assert od[0x6076].default == 10_000  # mN m: K_t = 1 N m/A times 10 A


def test_the_pdos_use_the_predefined_connection_set_and_fit_a_frame(od):
    # CiA 301's predefined connection set for node NODE, synchronous transmission: RPDO1 and
    # TPDO1 with every SYNC (type 1), TPDO2 with every tenth (type 10)
    for comm, cob, every in ((0x1400, 0x200, 1), (0x1800, 0x180, 1), (0x1801, 0x280, 10)):
        assert od[comm][1].default == cob + NODE and od[comm][2].default == every
    for mapping in (0x1600, 0x1A00, 0x1A01):
        n = od[mapping][0].default
        entries = [od[mapping][s].default for s in range(1, n + 1)]
        bits = 0
        for e in entries:
            index, sub, length = e >> 16, (e >> 8) & 0xFF, e & 0xFF
            var = od[index] if sub == 0 else od[index][sub]
            assert var.pdo_mappable, hex(e)
            assert length == {INTEGER16: 16, UNSIGNED16: 16, INTEGER32: 32}[var.data_type], hex(e)
            bits += length
        assert bits <= 64, (hex(mapping), bits)
    assert [od[0x1600][s].default for s in (1, 2)] == [0x60400010, 0x60710010]
