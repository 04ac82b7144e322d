"""Test helpers: the E2E checksum written independently of the Rust code (from the DBC comment),
a python-can listener, and starting/stopping bridge processes."""

from __future__ import annotations

import csv
import json
import socket
import subprocess
import threading
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
DBC = REPO / "can-bridge" / "hexapod.dbc"


def classic_messages(db) -> list:
    """The classic layout's messages of a cantools database (not FD, not the CO_ messages of the
    layout beside CANopen drives): what a bus with the DBC protocol carries."""
    return [m for m in db.messages if not m.is_fd and not m.name.startswith("CO_")]


def crc8_j1850(data: bytes) -> int:
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def message_crc(msg, data: bytes, cycle: int) -> int:
    """CRC of a frame of cantools message ``msg`` sent in the sender's ``cycle`` (its freshness
    value, whose low 4 bits are the Counter): the ID as 4 bytes little-endian, the cycle's low
    32 bits as 4 bytes little-endian, then the payload with the CRC signal's bits taken as 0
    (little-endian signals)."""
    sig = msg.get_signal_by_name("CRC")
    buf = bytearray(data)
    for i in range(sig.length):
        pos = sig.start + i
        buf[pos // 8] &= ~(1 << (pos % 8)) & 0xFF
    fv = (cycle & 0xFFFFFFFF).to_bytes(4, "little")
    return crc8_j1850(msg.frame_id.to_bytes(4, "little") + fv + bytes(buf))


def crc_ok(msg, data: bytes, cycle: int) -> bool:
    """Is the checksum right for a frame of the sender's ``cycle``?"""
    return len(data) == msg.length and msg.decode(data, decode_choices=False, scaling=False)["CRC"] == message_crc(
        msg, data, cycle
    )


def flip_one_bit(data: bytes, rng) -> bytes:
    """``data`` with one bit flipped: a corrupted frame whatever cycle a receiver takes it for
    (CRC-8/SAE-J1850 detects every error of up to 2 bits in the 16 bytes it covers, and a flipped
    Counter bit changes the cycle the receiver takes by one bit)."""
    out = bytearray(data)
    bit = rng.randrange(8 * len(out))
    out[bit // 8] ^= 1 << (bit % 8)
    return bytes(out)


class Listener:
    """python-can (interface socketcan) receiving every frame of a bus in a thread."""

    def __init__(self, channel: str, fd: bool = False):
        import can

        self.bus = can.Bus(interface="socketcan", channel=channel, fd=fd, receive_own_messages=False)
        # a large receive buffer: the guest is slow and the bridges fast (SO_RCVBUFFORCE as root)
        try:
            self.bus.socket.setsockopt(socket.SOL_SOCKET, 33, 16 << 20)
        except OSError:
            self.bus.socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 16 << 20)
        self.frames: list = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while not self._stop.is_set():
            m = self.bus.recv(0.2)
            if m is not None:
                self.frames.append(m)

    def stop(self, idle: float = 1.0):
        """Stop once nothing has arrived for ``idle`` seconds."""
        n = -1
        while n != len(self.frames):
            n = len(self.frames)
            time.sleep(idle)
        self._stop.set()
        self._thread.join()
        self.bus.shutdown()
        return self.frames


def start(bridge: Path, role: str, fmu: Path, out: Path, *args: str, bus: str = "vcan0") -> subprocess.Popen:
    cmd = [
        str(bridge),
        role,
        "--fmu",
        str(fmu),
        "--bus",
        bus,
        "--log",
        str(out / f"{role}.csv"),
        "--summary",
        str(out / f"{role}.json"),
        *args,
    ]
    err = open(out / f"{role}.stderr", "w")
    return subprocess.Popen(cmd, stdout=err, stderr=subprocess.STDOUT)


def finish(proc: subprocess.Popen, out: Path, role: str, timeout: float = 900) -> dict:
    rc = proc.wait(timeout)
    text = (out / f"{role}.stderr").read_text()
    assert rc == 0, f"can-bridge {role} exited with {rc}:\n{text[-3000:]}"
    return json.loads((out / f"{role}.json").read_text())


def read_log(path: Path) -> dict[str, np.ndarray]:
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        rows = [[float(x) if x else np.nan for x in row] for row in r]
    data = np.array(rows)
    return {n: data[:, i] for i, n in enumerate(head)}


def worst_difference(logs: dict[str, dict[str, np.ndarray]], ref) -> tuple[float, int]:
    """The largest difference between the bridge nodes' logs (``{"plant": robot log,
    "controller": controller log}``) and a direct co-simulation's result ``ref`` over every
    column the two share (the FMUs' outputs; a log also holds the inputs), and how many
    columns that was."""
    worst, compared = 0.0, 0
    for role, log in logs.items():
        for name, values in log.items():
            if f"{role}.{name}" in ref.dtype.names:
                worst = max(worst, float(np.max(np.abs(values - ref[f"{role}.{name}"]))))
                compared += 1
    return worst, compared


def unique_frames(frames, frame_id: int) -> list:
    """The frames of one identifier in the order of their rolling counters (read through the
    DBC), start-up copies of earlier frames (the same counter again, or an older one) removed:
    what an E2E receiver accepts, in order from counter 0."""
    msg = _db().get_message_by_frame_id(frame_id)
    out, expected = [], 0
    for m in frames:
        if m.arbitration_id != frame_id:
            continue
        if msg.decode(bytes(m.data), scaling=False)["Counter"] == expected:
            out.append(m)
            expected = (expected + 1) % 16
    return out


_DB = None


def _db():
    global _DB
    if _DB is None:
        import cantools

        _DB = cantools.database.load_file(str(DBC))
    return _DB
