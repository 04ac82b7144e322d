"""The CAN bridge on a real SocketCAN bus (vcan0 of a Linux kernel), both hexapod roles.

Runs inside the QEMU guest of scripts/vcan-vm (``make test-vcan``). The guest emulates the CPU
(TCG), about 90x slower than this host for the plant's floating-point work. The plant runs at
its default engine and step (the reduced engine is fast enough for that even emulated; rapier
needed 5 ms here), and the real-time tests use the mock FMUs (fmu-mocks), which keep up with the wall
clock even when emulated. The driver logic, codec and timing under test are the bridge's, not the FMUs'.
"""

from __future__ import annotations

import hashlib
import json
import os
import random
import shutil
import signal
import subprocess
import threading
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from canhelp import (
    DBC,
    Listener,
    classic_messages,
    crc_ok,
    finish,
    flip_one_bit,
    read_log,
    start,
    unique_frames,
    worst_difference,
)
from conftest import BUS, REPO

ARTEFACTS = Path(os.environ.get("HEXAPOD_VCAN_ARTEFACTS", REPO / "build" / "vcan"))

DURATION = 20.0  # s of simulated walking (Case B, 6-DoF control); tests/test_vcan_walk.py too
PERIOD = 0.01  # s, the controller's default sample period
FLOOD_PARTS = 3  # the flood is judged in each of this many equal parts of the traffic's span
FLOOD_KINDS = ("unknown", "checksum", "length", "replay", "remote")
CYCLES = round(DURATION / PERIOD)
CTRL_SETS = {"control.mode": 3, "posture.Kt": 1.0, "gait.cycles": 4}
PLANT_SETS = {"terrain.bump.enabled": False}


def sets(values: dict) -> list[str]:
    out = []
    for k, v in values.items():
        out += ["--set", f"{k}={str(v).lower() if isinstance(v, bool) else v}"]
    return out


def run_pair(bridge, fmus, out, duration, *extra, flood=None, ctrl_extra=(), robot_extra=(), listen=True):
    """Both roles in lockstep; returns their logs, summaries and the frames python-can saw."""
    lis = Listener(BUS) if listen else None
    dump = subprocess.Popen(["candump", "-L", BUS], stdout=open(out / "candump.log", "w"), stderr=subprocess.DEVNULL)
    time.sleep(0.3)
    common = ["--mode", "lockstep", "--duration", str(duration), *extra]
    robot = start(bridge, "robot", fmus["plant"], out, *common, *sets(PLANT_SETS), *robot_extra)
    ctrl = start(bridge, "controller", fmus["controller"], out, *common, *sets(CTRL_SETS), *ctrl_extra)
    flooder = flood(lambda: robot.poll() is not None and ctrl.poll() is not None) if flood else None
    rs = finish(robot, out, "robot")
    cs = finish(ctrl, out, "controller")
    sent = flooder() if flooder else 0
    frames = lis.stop() if lis else []
    time.sleep(0.5)
    dump.send_signal(signal.SIGINT)
    dump.wait(30)
    return SimpleNamespace(
        out=out,
        robot=read_log(out / "robot.csv"),
        ctrl=read_log(out / "controller.csv"),
        rs=rs,
        cs=cs,
        frames=frames,
        flood_sent=sent,
    )


@pytest.fixture(scope="module")
def walk(bridge, real_fmus):
    """The 20 s walk over vcan0. Its logs stay in build/vcan/walk/ (the repository is shared
    writable with the guest), where tests/test_vcan_walk.py compares them on the host with the
    direct co-simulation."""
    out = ARTEFACTS / "walk"
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    run = run_pair(bridge, real_fmus, out, DURATION)
    manifest = {
        "duration_s": DURATION,
        "controller": CTRL_SETS,
        "plant": PLANT_SETS,
        "sha256": {role: hashlib.sha256(p.read_bytes()).hexdigest() for role, p in real_fmus.items()},
    }
    (out / "manifest.json").write_text(json.dumps(manifest, indent=1))
    return run


@pytest.fixture(scope="module")
def db():
    import cantools

    return cantools.database.load_file(str(DBC))


def master(real_fmus, quantize):
    from hexapod_cosim.master import run_cosimulation

    return run_cosimulation(
        real_fmus,
        stop_time=DURATION,
        parameters={"controller": CTRL_SETS, "plant": PLANT_SETS},
        quantize=quantize,
        progress=False,
    ).data


def test_the_walk_ran_every_cycle_with_nothing_rejected(walk):
    for s, other in ((walk.rs, walk.cs), (walk.cs, walk.rs)):
        assert s["cycles"] == CYCLES
        copies = sum(m["repeated_counter"] + m["stale_counter"] for m in s["messages"].values())
        # nothing rejected but copies of the other node's start-up frames (cycles 0 and 1)
        assert s["rejected_total"] == copies <= 2 * other["startup_repeats"] * len(s["messages"]), s
    assert walk.rs["watchdog_fault_periods"] == 0 and walk.rs["current_limited_periods"] == 0
    # it walked: about 0.2 m forward in 20 s (2 gait cycles of 0.1 m)
    assert 0.15 < walk.robot["body.y"][-1] < 0.25


def test_lockstep_over_vcan_equals_the_quantised_direct_cosimulation(walk, real_fmus):
    from hexapod_cosim.canbus import bus_quantization

    ref = master(real_fmus, bus_quantization())
    assert ref.shape[0] == CYCLES + 1 == walk.robot["time"].shape[0]
    worst, compared = worst_difference({"plant": walk.robot, "controller": walk.ctrl}, ref)
    assert compared == 48  # 30 sensor outputs of the plant, 18 currents of the controller
    assert worst <= 1e-9, worst


# the log column each signal's value must equal (as received by the other side)
def expected_value(walk, msg_name: str, sig: str, k: int) -> float:
    if sig.endswith("_current"):
        i, j = sig[3], sig.split("_")[1]
        return walk.robot[f"leg[{i}].{j}.current"][k]
    if sig.endswith("_angle"):
        i, j = sig[3], sig.split("_")[1]
        return walk.ctrl[f"leg[{i}].{j}.angle"][k]
    if sig.endswith("_force"):
        return walk.ctrl[f"leg[{sig[3]}].foot.force"][k]
    return walk.ctrl[f"body.{sig}"][k]


def test_python_can_and_cantools_decode_the_live_frames_to_the_exchanged_values(walk, db):
    checked = 0
    for msg in classic_messages(db):
        frames = unique_frames(walk.frames, msg.frame_id)
        assert len(frames) == CYCLES, f"{msg.name}: {len(frames)} frames"
        for k in range(0, CYCLES, 7):
            f = frames[k]
            data = bytes(f.data)
            assert crc_ok(msg, data, k), f"{msg.name} cycle {k}: checksum"
            d = msg.decode(data)
            assert d["Counter"] == k % 16
            if msg.name == "Heartbeat":
                assert d["cycle"] == k and d["enable"] == 1
            elif msg.name == "DriverStatus":
                assert d["robot_cycle"] == k and d["watchdog_fault"] == 0
            else:
                for sig in msg.signal_tree:
                    if sig in ("Counter", "CRC"):
                        continue
                    assert d[sig] == pytest.approx(expected_value(walk, msg.name, sig, k), abs=1e-12), (
                        msg.name,
                        sig,
                        k,
                    )
                    checked += 1
    assert checked > 5000


def parse_candump(path):
    """``(t) iface ID#DATA`` / ``ID##F DATA`` lines -> list of (id, bytes)."""
    out = []
    for line in path.read_text().splitlines():
        _, _, frame = line.split()
        ident, _, data = frame.partition("#")
        if data.startswith("#"):
            data = data[2:]  # FD: flags nibble
        out.append((int(ident, 16), bytes.fromhex(data)))
    return out


def test_a_candump_log_of_the_run_decodes_with_cantools(walk, db):
    import can

    frames = [can.Message(arbitration_id=i, data=d) for i, d in parse_candump(walk.out / "candump.log")]
    by_id = {m.frame_id: [bytes(f.data) for f in unique_frames(frames, m.frame_id)] for m in classic_messages(db)}
    live = {m.frame_id: [bytes(f.data) for f in unique_frames(walk.frames, m.frame_id)] for m in classic_messages(db)}
    for msg in classic_messages(db):
        assert by_id.get(msg.frame_id) == live[msg.frame_id], msg.name
        last = msg.decode(by_id[msg.frame_id][-1])
        assert last["Counter"] == (CYCLES - 1) % 16


def send(bus, frame) -> bool:
    """Send one frame; a full transmit queue drops it (after a millisecond's pause)."""
    import can

    try:
        bus.send(frame)
    except can.CanError:
        time.sleep(0.001)
        return False
    return True


def third_node(run, summary):
    """A third node on the bus beside the pair, for ``run_pair(flood=...)``: ``begin(done)``
    opens a python-can bus and runs ``run(bus, finished)`` in a thread until ``done()`` (or the
    end); the returned ``end()`` stops it and gives ``summary()``."""
    import can

    def begin(done):
        bus = can.Bus(interface="socketcan", channel=BUS, receive_own_messages=False)
        stop = threading.Event()
        t = threading.Thread(target=run, args=(bus, lambda: stop.is_set() or done()), daemon=True)
        t.start()

        def end():
            stop.set()
            t.join()
            bus.shutdown()
            return summary()

        return end

    return begin


def flood_with(kinds_sent: dict):
    """A flooder: unrelated IDs, bad checksums, wrong lengths, remote (RTR) frames and replayed
    (stale or repeated counter) frames, as fast as python-can goes, until ``done()``.

    Besides the count per kind in ``kinds_sent``, it records when (monotonic clock) it saw
    legitimate bus traffic first and last (``kinds_sent["_active"]``) and when each kind was
    sent (``kinds_sent["_times"][kind]``): how fast python-can floods depends on the emulated
    guest's speed, so the test judges the flood by its presence throughout the run, not by a
    total."""
    import can
    import cantools

    db = cantools.database.load_file(str(DBC))
    msgs = classic_messages(db)
    recent: dict[int, list[bytes]] = {}
    active: list[float] = []
    times: dict[str, list[float]] = {}

    def run(bus, finished):
        rng = random.Random(7)
        while not finished():
            while (m := bus.recv(0)) is not None:
                now = time.monotonic()
                active[:] = [active[0] if active else now, now]
                lst = recent.setdefault(m.arbitration_id, [])
                lst.append(bytes(m.data))
                del lst[:-8]
            msg = rng.choice(msgs)
            kind = rng.choice(FLOOD_KINDS)
            if kind == "unknown":
                frame = can.Message(arbitration_id=rng.randrange(0x700, 0x7FF), data=bytes(8), is_extended_id=False)
            elif kind == "checksum":  # a frame of the bus with one bit flipped
                old = recent.get(msg.frame_id)
                if not old:
                    continue
                data = flip_one_bit(rng.choice(old), rng)
                frame = can.Message(arbitration_id=msg.frame_id, data=data, is_extended_id=False)
            elif kind == "remote":  # an RTR frame of a message of the layout
                frame = can.Message(arbitration_id=msg.frame_id, is_remote_frame=True, dlc=8, is_extended_id=False)
            elif kind == "length":
                frame = can.Message(
                    arbitration_id=msg.frame_id, data=rng.randbytes(rng.randrange(0, 8)), is_extended_id=False
                )
            else:
                old = recent.get(msg.frame_id)
                if not old:
                    continue
                frame = can.Message(arbitration_id=msg.frame_id, data=rng.choice(old), is_extended_id=False)
            if send(bus, frame):
                kinds_sent[kind] = kinds_sent.get(kind, 0) + 1
                times.setdefault(kind, []).append(time.monotonic())

    def summary():
        total = sum(kinds_sent.values())
        kinds_sent["_active"] = active
        kinds_sent["_times"] = times
        return total

    return third_node(run, summary)


def test_a_flood_of_corrupted_and_unrelated_frames_changes_nothing_and_is_counted(walk, bridge, real_fmus, tmp_path):
    kinds: dict[str, int] = {}
    dur = 3.0
    decoder = subprocess.Popen(
        [str(bridge), "decode", "--bus", BUS, "--json", "--duration", "60"],
        stdout=open(tmp_path / "decode.jsonl", "w"),
        stderr=subprocess.PIPE,
        text=True,
    )
    run = run_pair(bridge, real_fmus, tmp_path, dur, flood=flood_with(kinds), listen=False)
    decoder.send_signal(signal.SIGTERM)
    decoder.wait(30)
    # The flood must be there throughout the run, every kind of it: each kind was sent in each
    # third of the span over which the flooder saw the nodes' traffic (ours). Not a total, which
    # measures the guest's speed (1985 frames in CI on 2026-12-15 against > 2000 before), and
    # not short windows of wall time, which measure the guest's scheduling: the emulated guest's
    # python-can sends about 15-20 frames of a kind per second, yet in CI on 2026-12-25 'remote'
    # was missing from 2 of 16 1 s windows with 240 sent in all (at 15 a second a kind misses a
    # whole second by chance with odds of e^-15: the flooder thread was not scheduled), and with
    # 0.1 s windows 'unknown' was missing from 92 of 247.
    first, last = kinds.pop("_active")
    times = kinds.pop("_times")
    assert last - first >= 2.0, f"the flooder saw bus traffic for only {last - first:.2f} s"
    span = (last - first) / FLOOD_PARTS
    for kind in FLOOD_KINDS:
        parts = {min(int((t - first) / span), FLOOD_PARTS - 1) for t in times.get(kind, []) if first <= t <= last}
        assert parts == set(range(FLOOD_PARTS)), (kind, sorted(parts), kinds)
    n = round(dur / PERIOD) + 1
    for a, b in ((run.robot, walk.robot), (run.ctrl, walk.ctrl)):
        for name in a:
            assert np.array_equal(a[name][: n - 1], b[name][: n - 1], equal_nan=True), f"{name} changed under the flood"
    for s in (run.rs, run.cs):
        m = s["messages"].values()
        # the flipped-bit and replayed frames are copies of earlier cycles' frames: their counter
        # or their place in the cycle (before the sender's heartbeat) rejects them before their
        # checksum is looked at (the checksum itself: the codec's tests)
        assert sum(x["wrong_length"] for x in m) > 0 and s["unknown_id"] > 0
        assert sum(x["stale_counter"] + x["repeated_counter"] + x["no_freshness"] for x in m) > 0
        assert all(x["accepted"] == s["cycles"] for x in m), m
        assert s["remote_frames"] > 0  # RTR frames are counted (issue 14 §2), apart from the rest
    # the live decoder took all of it without failing
    lines = [json.loads(line) for line in (tmp_path / "decode.jsonl").read_text().splitlines()]
    assert any("rejected" in x for x in lines) and any(x.get("unknown") for x in lines)
    assert any(x.get("remote") for x in lines)
    assert sum("signals" in x for x in lines) >= 19 * round(dur / PERIOD)


def replay_with(capture, counts: dict):
    """Two replayers at once, as fast as python-can goes, until ``done()`` (issue 14 §1):

    - *one cycle's frames for the rest of the run*: the 19 frames of cycle 5 (each message's
      first frame with Counter 5, taken from the bus), sent again and again;
    - *a whole earlier capture in a loop*: the clean walk's frames of cycles 1000-1999 in their
      order, over and over (frames from the future of this 3 s run, so never the same bytes as
      a frame of it; the older cycles' frames of the capture would be the run's own frames).

    A 4-bit counter repeats every 16 cycles, so 1 in 16 of these frames carries the counter the
    receiver expects; only the checksum over the full cycle number tells it from the real one.
    ``counts`` receives the frames sent of each kind."""
    import can
    import cantools

    db = cantools.database.load_file(str(DBC))
    classic = {m.frame_id: m for m in classic_messages(db)}
    late = [bytes(f.data) for f in capture]  # aligned with ids below
    ids = [f.arbitration_id for f in capture]
    loop = [(i, d) for i, d in zip(ids, late, strict=True) if i in classic]
    per_id = {i: [d for j, d in loop if j == i] for i in classic}
    loop = [(i, per_id[i][k]) for k in range(1000, min(len(v) for v in per_id.values())) for i in classic]
    assert loop, "the clean walk's capture is too short to replay cycles 1000 on"

    cycle5: dict[int, bytes] = {}

    def run(bus, finished):
        n = 0
        while not finished():
            while len(cycle5) < len(classic) and (m := bus.recv(0)) is not None:
                msg = classic.get(m.arbitration_id)
                if msg is not None and m.arbitration_id not in cycle5 and len(m.data) == msg.length:
                    if msg.decode(bytes(m.data), scaling=False, decode_choices=False)["Counter"] == 5:
                        cycle5[m.arbitration_id] = bytes(m.data)
            frames = []
            if len(cycle5) == len(classic):
                i = list(cycle5)[n % len(cycle5)]
                frames.append(("cycle5", i, cycle5[i]))
            i, d = loop[n % len(loop)]
            frames.append(("capture", i, d))
            n += 1
            for kind, i, d in frames:
                if send(bus, can.Message(arbitration_id=i, data=d, is_extended_id=False)):
                    counts[kind] = counts.get(kind, 0) + 1

    return third_node(run, lambda: sum(counts.values()))


def test_replayed_old_frames_change_nothing_and_are_rejected(walk, bridge, real_fmus, tmp_path):
    # Criterion (issue 14 §1): with one cycle's frames replayed for the rest of the run and an
    # earlier capture replayed in a loop, both nodes' logs are bit-identical to the clean walk's,
    # every message is accepted exactly once per cycle (so no replayed frame was taken), and the
    # replayed frames are counted as rejected: stale when their counter names another cycle (15
    # in 16), else for coming before the sender's heartbeat of the cycle or for their checksum
    # (docs/decisions.md "CAN bridge").
    counts: dict[str, int] = {}
    dur = 3.0
    run = run_pair(bridge, real_fmus, tmp_path, dur, flood=replay_with(walk.frames, counts), listen=False)
    assert counts.get("cycle5", 0) > 100 and counts.get("capture", 0) > 100, counts
    n = round(dur / PERIOD) + 1
    for a, b in ((run.robot, walk.robot), (run.ctrl, walk.ctrl)):
        for name in a:
            assert np.array_equal(a[name][: n - 1], b[name][: n - 1], equal_nan=True), f"{name} changed by the replays"
    for s in (run.rs, run.cs):
        m = s["messages"]
        assert all(x["accepted"] == s["cycles"] == round(dur / PERIOD) for x in m.values()), m
        stale = sum(x["stale_counter"] for x in m.values())
        # counter matching: before the sender's heartbeat of the cycle, or a wrong checksum
        matching = sum(x["no_freshness"] + x["bad_checksum"] for x in m.values())
        copies = sum(x["repeated_counter"] for x in m.values())  # and the start-up copies
        assert s["rejected_total"] == stale + matching + copies and stale > matching, s
        assert s["cycle_mismatches"] == 0 and s.get("watchdog_fault_periods", 0) == 0


def largest_gap_before(frames, frame_id: int, until: float) -> float:
    """The largest interval (s, kernel receive timestamps) without a frame of one ID before
    ``until``: between consecutive frames, and from the last one to ``until``."""
    t = [f.timestamp for f in frames if f.arbitration_id == frame_id and f.timestamp < until]
    return float(np.max(np.diff([*t, until]))) if t else 0.0


def test_the_drivers_fault_and_zero_the_currents_within_two_periods_of_a_stopped_controller(
    bridge, mock_fmus, tmp_path
):
    import cantools

    db = cantools.database.load_file(str(DBC))
    st = db.get_message_by_name("DriverStatus")
    hb = db.get_message_by_name("Heartbeat")
    # The controller is killed after the robot has received 30 heartbeats of it (3 s of
    # steady commands, the watchdog armed), counted live on the bus: not after a fixed wall
    # time, because the emulated guest loads an FMU in 1-4 s, and a kill 4.5 s after the start
    # came as early as robot cycle 9 (CI and here, 2026-12-15: read as "stalls" at first).
    # The guest can also stall for real: a trip before the controller's last heartbeat must
    # be justified by a gap of at least 1.5 periods in its heartbeats (kernel timestamps),
    # and is then run again (at most 3 runs); without such a gap it is a spurious trip and
    # fails at once.
    period = 0.1
    stalls = []
    for attempt in range(3):
        out = tmp_path / f"run{attempt}"
        out.mkdir()
        lis = Listener(BUS)
        rt = ["--mode", "realtime", "--period", str(period)]
        robot = start(bridge, "robot", mock_fmus["plant"], out, *rt, "--duration", "120")
        # --on-sensor-loss continue: a guest run stopped the controller at its 7th cycle once
        # (not traced; see the start test), and the controller's policy is not this test's
        # subject: the drivers' watchdog after its death is
        ctrl = start(
            bridge, "controller", mock_fmus["controller"], out, *rt, "--duration", "120", "--on-sensor-loss", "continue"
        )

        def seen(frame_id, until=lambda f: True, lis=lis):
            return [f for f in list(lis.frames) if f.arbitration_id == frame_id and until(f)]

        deadline = time.monotonic() + 90
        while len(seen(hb.frame_id)) < 30 and time.monotonic() < deadline:
            time.sleep(0.05)
        if len(seen(hb.frame_id)) < 30:
            ctrl.kill()
            robot.kill()
            logs = "".join(f"\n{r}: " + (out / f"{r}.stderr").read_text()[-2000:] for r in ("controller", "robot"))
            pytest.fail(f"the controller sent {len(seen(hb.frame_id))}, not 30 heartbeats, within 90 s{logs}")
        ctrl.kill()  # the controller dies mid-run
        ctrl.wait(30)

        def tripped(f):
            return st.decode(bytes(f.data))["watchdog_fault"] == 1

        deadline = time.monotonic() + 30
        while not seen(st.frame_id, tripped) and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(1.0)  # a few periods of the tripped state
        robot.send_signal(signal.SIGTERM)  # ends the run cleanly, log and summary written
        rs = finish(robot, out, "robot")
        frames = lis.stop()
        log = read_log(out / "robot.csv")
        fault = log["driver.watchdog_fault"]
        first = int(np.argmax(fault == 1.0))
        assert fault[first] == 1.0, "the watchdog never tripped"
        missed = log["driver.missed_periods"][:first]
        last_ok = int(np.flatnonzero(missed == 0)[-1])
        assert first - last_ok <= 2, f"fault at cycle {first}, last valid command set at cycle {last_ok}"
        status = [(f.timestamp, st.decode(bytes(f.data))) for f in frames if f.arbitration_id == st.frame_id]
        t_fault = next(t for t, d in status if d["watchdog_fault"] == 1)
        t_last_heartbeat = max(f.timestamp for f in frames if f.arbitration_id == hb.frame_id)
        if t_fault > t_last_heartbeat:
            break
        gap = largest_gap_before(frames, hb.frame_id, t_fault)
        assert gap >= 1.5 * period, (
            f"the watchdog tripped at cycle {first} while the controller kept its period (largest gap {gap:.3f} s)"
        )
        stalls.append(f"run {attempt}: trip at cycle {first} after a {gap:.3f} s stall")
    else:
        pytest.fail(f"the guest stalled in every run: {stalls}")
    currents = [c for c in log if c.endswith(".current")]
    assert len(currents) == 18
    assert all(np.all(log[c][first:-1] == 0.0) for c in currents)
    # the status frames on the bus say so, from the same cycle on
    first_frame = next(d for _, d in status if d["watchdog_fault"] == 1)
    assert first_frame["robot_cycle"] == first
    # and `disabled` = "enable is 0 or missing" (DBC) in every status frame once the heartbeat is
    # gone (issue 14: it stayed 0 for 688 periods)
    after = [d for t, d in status if t > t_last_heartbeat + 1.5 * period]
    assert after and all(d["disabled"] == 1 for d in after)
    assert rs["first_watchdog_fault_cycle"] == first
    # real-time figures are reported
    t = rs["timing"]
    assert t["latency_samples"] > 20 and 0 < t["latency_mean_s"] < 0.5 and t["jitter_max_s"] >= 0
    assert isinstance(t["deadline_misses"], int)


def test_a_controller_started_first_sends_nothing_until_its_robot_is_on_the_bus(bridge, mock_fmus, tmp_path, db):
    """The real-time start on a kernel bus: the controller (mock FMU, 0.1 s periods) is started
    3 s before its robot. Criteria (written before the first run): on vcan0, seen by python-can,
    no Heartbeat comes before the robot's first DriverStatus; the controller runs all its 20
    cycles and exits 0 after a start wait, and its log's first row holds a value in every input.
    (First written with a start wait of at least 2.5 s, which forgot that the guest loads an FMU
    in 1-4 s: the wait is the 3 s less the controller's load plus the robot's, 2.1 s in a run.)"""
    lis = Listener(BUS)
    rt = ["--mode", "realtime", "--period", "0.1"]
    # --on-sensor-loss continue: in the guest the controller stopped on a "lost robot" at its
    # cycles 4..=5 once (the robot's first periods in the emulated CPU, not traced); that
    # policy is not this test's subject
    ctrl = start(
        bridge, "controller", mock_fmus["controller"], tmp_path, *rt, "--duration", "2", "--on-sensor-loss", "continue"
    )
    time.sleep(3)
    robot = start(bridge, "robot", mock_fmus["plant"], tmp_path, *rt, "--duration", "4")
    cs = finish(ctrl, tmp_path, "controller", timeout=120)
    rs = finish(robot, tmp_path, "robot", timeout=120)
    frames = lis.stop()
    ids = [f.arbitration_id for f in frames]
    heartbeat, status = db.get_message_by_name("Heartbeat").frame_id, db.get_message_by_name("DriverStatus").frame_id
    assert status in ids and heartbeat in ids, set(ids)
    assert ids.index(status) < ids.index(heartbeat), "a heartbeat before the robot's first status"
    assert cs["cycles"] == 20 and cs["start_wait_s"] > 0, cs
    assert rs["first_watchdog_fault_cycle"] is None, rs
    log = read_log(tmp_path / "controller.csv")
    inputs = [n for n in log if n.endswith(".angle") or n.startswith("body.") or n.endswith(".force")]
    assert inputs and all(np.isfinite(log[n][0]) for n in inputs), {n: log[n][0] for n in inputs}


def run_with_a_stall(bridge, mock_fmus, out, stalled, *extra, period=0.1, stall=1.0):
    """The pair in real time on vcan0 (mock FMUs, 0.1 s periods; the robot runs 60 s, the
    controller 8 s with `extra`), with the `stalled` process ("controller" or "robot") stopped
    by SIGSTOP for `stall` s once the controller has sent 30 heartbeats (counted live on the
    bus: the emulated guest loads an FMU in 1-4 s). Returns the controller's exit code, standard
    error and summary, the robot's summary, the frames, and the stall's wall time and the
    controller's cycle then."""
    import cantools

    hb = cantools.database.load_file(str(DBC)).get_message_by_name("Heartbeat")
    out.mkdir()
    lis = Listener(BUS)
    rt = ["--mode", "realtime", "--period", str(period)]
    robot = start(bridge, "robot", mock_fmus["plant"], out, *rt, "--duration", "60")
    ctrl = start(bridge, "controller", mock_fmus["controller"], out, *rt, "--duration", "8", *extra)
    deadline = time.monotonic() + 90
    beats = []
    while len(beats) < 30 and time.monotonic() < deadline:
        time.sleep(0.05)
        beats = [f for f in list(lis.frames) if f.arbitration_id == hb.frame_id]
    assert len(beats) >= 30, "the controller sent no 30 heartbeats within 90 s"
    victim = {"controller": ctrl, "robot": robot}[stalled]
    t_stall, cycle_at_stall = time.time(), hb.decode(bytes(beats[-1].data))["cycle"]
    victim.send_signal(signal.SIGSTOP)
    time.sleep(stall)
    victim.send_signal(signal.SIGCONT)
    rc = ctrl.wait(120)
    robot.send_signal(signal.SIGTERM)
    rs = finish(robot, out, "robot")
    return SimpleNamespace(
        rc=rc,
        err=(out / "controller.stderr").read_text(),
        summary=json.loads((out / "controller.json").read_text()),
        robot=rs,
        frames=lis.stop(),
        t_stall=t_stall,
        cycle_at_stall=cycle_at_stall,
    )


@pytest.mark.parametrize("policy", ["stop", "reset"])
def test_a_stalled_controller_answers_the_drivers_fault_by_its_policy(bridge, mock_fmus, tmp_path, policy):
    """`--on-drive-fault` on a kernel bus: the controller process is stopped (SIGSTOP) for 1 s,
    10 of its 0.1 s periods, after the robot has received 30 of its heartbeats, so the robot's
    drivers latch the watchdog fault. Criteria (written before the first run): `stop` (the
    default) ends the controller with exit 1 and one line naming the fault, after its stall
    began, its summary written; `reset` runs it to its end with exit 0, every fault counted is
    acknowledged and recovered, and the bus shows the acknowledgement (a heartbeat with enable
    = 0 while the drivers report the fault) and the drivers' status back without the fault, and
    its last heartbeat, at its end, disables the drivers (enable = 0). A trip before the stall
    (the emulated guest can stall by itself) runs the test again, at most 3 runs, as in the
    watchdog test above."""
    import cantools

    db = cantools.database.load_file(str(DBC))
    st, hb = db.get_message_by_name("DriverStatus"), db.get_message_by_name("Heartbeat")
    # The guest has one vCPU: the controller's catch-up after its stall (its missed cycles back
    # to back) most likely starves the robot process, whose frames then did not come for 2
    # periods right after the catch-up in 1 of 4 runs (2026-12-25), which stopped the controller
    # by the default --on-sensor-loss stop. Riding out a stall is `reset` with `--on-sensor-loss continue`;
    # the sensor-loss policy has its own test below.
    extra = [] if policy == "stop" else ["--on-drive-fault", policy, "--on-sensor-loss", "continue"]
    early = []
    for attempt in range(3):
        r = run_with_a_stall(bridge, mock_fmus, tmp_path / f"run{attempt}", "controller", *extra)
        status = [(f.timestamp, st.decode(bytes(f.data))) for f in r.frames if f.arbitration_id == st.frame_id]
        t_first_fault = next((t for t, d in status if d["watchdog_fault"] == 1), None)
        if t_first_fault is not None and t_first_fault < r.t_stall:
            early.append(f"run {attempt}: the drivers tripped before the stall")
            continue
        break
    else:
        pytest.fail(f"the guest stalled before the injected stall in every run: {early}")
    assert t_first_fault is not None, "the stall tripped no watchdog"
    summary, faults = r.summary, r.summary["drive_faults"]
    if policy == "stop":
        assert r.rc == 1, r.err
        last = r.err.strip().splitlines()[-1]
        assert last.startswith("can-bridge: fault of the motor drivers at cycle ") and "the run stops" in last, r.err
        assert faults["stopped_by"] in last and summary["cycles"] < 80, summary
        return
    assert r.rc == 0, (
        f"{r.err}\ncontroller: {summary['held_sensor_cycles']}, {summary['timing']}\nrobot: {r.robot['timing']}"
    )
    assert summary["cycles"] == 80 and faults["faults"] >= 1, summary
    assert faults["acknowledged"] == faults["faults"] == faults["recovered"], faults
    beats = [(f.timestamp, hb.decode(bytes(f.data))) for f in r.frames if f.arbitration_id == hb.frame_id]
    acks = [t for t, d in beats[:-1] if t > t_first_fault and d["enable"] == 0]
    assert acks, "no heartbeat with enable = 0 after the fault"
    assert any(t > acks[0] and d["watchdog_fault"] == 0 for t, d in status), "the fault was never cleared"
    assert beats[-2][1]["enable"] == 1, "enabled again until the end"
    assert beats[-1][1]["enable"] == 0, "the controller's last heartbeat disables the drivers"


@pytest.mark.parametrize("policy", ["stop", "continue"])
def test_a_stalled_robot_ends_the_controller_by_its_sensor_loss_policy(bridge, mock_fmus, tmp_path, policy):
    """`--on-sensor-loss` on a kernel bus: the robot process is stopped (SIGSTOP) for 1 s, 10 of
    its 0.1 s periods, after the controller has sent 30 heartbeats, so its sensor frames stop.
    Criteria (written before the first run): `stop` (the default) ends the controller with
    exit 1 and one line naming the cycles without the robot's frames, 2 periods after they
    stopped (the default timeout), at or after the cycle of the stall; `continue` runs it to
    its end with exit 0, at least 5 of the 10 periods counted as held, and a warning. Either way
    the robot's drivers never fault: they do not take their own catch-up after the stall for a
    silent controller, and the controller's end disables them. A run of held cycles before the
    stall (the emulated guest can stall by itself) runs the test again, at most 3 runs."""
    extra = [] if policy == "stop" else ["--on-sensor-loss", policy]
    early = []
    for attempt in range(3):
        r = run_with_a_stall(bridge, mock_fmus, tmp_path / f"run{attempt}", "robot", *extra)
        held = r.summary["held_sensor_cycles"]
        if held["longest"] >= 2 and held["longest_from_cycle"] < r.cycle_at_stall - 1:
            early.append(f"run {attempt}: held from cycle {held['longest_from_cycle']}, stall at {r.cycle_at_stall}")
            continue
        break
    else:
        pytest.fail(f"the guest stalled before the injected stall in every run: {early}")
    assert r.robot["first_watchdog_fault_cycle"] is None, r.robot
    if policy == "stop":
        assert r.rc == 1, r.err
        last = r.err.strip().splitlines()[-1]
        assert last.startswith("can-bridge: the robot's sensor frames did not come for 2 periods (cycles "), r.err
        assert held["stopped_by"] in last and held["longest"] == 2, held
        assert r.summary["cycles"] == held["longest_from_cycle"] + 1 < 80, r.summary
        return
    assert r.rc == 0, r.err
    assert r.summary["cycles"] == 80 and held["stopped_by"] is None, r.summary
    assert 5 <= held["longest"] <= held["total"], held
    assert "warning: the robot's sensor frames did not come for" in r.err, r.err


def test_the_fd_layout_runs_at_1_khz(bridge, real_fmus, tmp_path, db):
    lis = Listener(BUS, fd=True)
    common = ["--mode", "lockstep", "--fd", "--period", "0.001", "--duration", "0.3"]
    robot = start(bridge, "robot", real_fmus["plant"], tmp_path, *common, "--set", "terrain.bump.enabled=false")
    ctrl = start(bridge, "controller", real_fmus["controller"], tmp_path, *common, "--set", "control.mode=3")
    rs, cs = finish(robot, tmp_path, "robot"), finish(ctrl, tmp_path, "controller")
    frames = lis.stop()
    assert rs["cycles"] == cs["cycles"] == 300
    for s in (rs, cs):
        assert s["rejected_total"] == sum(m["repeated_counter"] + m["stale_counter"] for m in s["messages"].values())
    sensors = db.get_message_by_name("FD_Sensors")
    fd = unique_frames(frames, sensors.frame_id)
    assert len(fd) == 300 and all(f.is_fd and len(f.data) == 64 for f in fd)
    log = read_log(tmp_path / "controller.csv")
    d = sensors.decode(bytes(fd[123].data))
    assert d["pitch"] == pytest.approx(log["body.pitch"][123], abs=1e-12)
    assert crc_ok(sensors, bytes(fd[123].data), 123)


def test_cli_errors_are_one_line_and_non_zero(bridge, real_fmus, tmp_path):
    r = subprocess.run(
        [str(bridge), "robot", "--fmu", str(real_fmus["plant"]), "--bus", "nosuchcan9"], capture_output=True, text=True
    )
    assert r.returncode != 0 and "nosuchcan9" in r.stderr and r.stderr.count("\n") == 1, r.stderr
    (tmp_path / "m.toml").write_text(
        'node = "Robot"\nrole = "plain"\n[[rx]]\nsignal = "leg9_thigh_current"\nvariable = "leg[1].thigh.current"\n'
    )
    r = subprocess.run(
        [str(bridge), "gateway", "--fmu", str(real_fmus["plant"]), "--bus", BUS, "--mapping", str(tmp_path / "m.toml")],
        capture_output=True,
        text=True,
    )
    assert r.returncode != 0 and "unknown signal 'leg9_thigh_current'" in r.stderr, r.stderr
