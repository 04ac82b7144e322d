//! Both hexapod roles over the in-process bus, with the real FMUs. The same runs over a real
//! vcan0 bus are in tests/vcan/ (Python, inside the QEMU guest).

mod common;

use std::collections::HashMap;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use can_bridge::bus::{Bus, Frame, InProcessBus, InProcessHub};
use can_bridge::codec;
use can_bridge::dbc::{Database, Layout};
use can_bridge::mapping;
use can_bridge::pacing::Mode;
use common::{Pace, Rng, Run, run_node};

/// A third node on the bus beside the pair, until the flag is set: returns a count.
type Third<'a> = &'a (dyn Fn(&mut InProcessBus, &AtomicBool) -> u64 + Sync);

fn pair(db: &Database, mode: Mode, duration: f64, dir: &Path, flood: bool) -> (Run, Run, u64) {
    let flooder = |bus: &mut InProcessBus, done: &AtomicBool| flood_frames(db, bus, done);
    pair_with(db, mode, duration, dir, if flood { Some(&flooder) } else { None })
}

fn pair_with(db: &Database, mode: Mode, duration: f64, dir: &Path, third: Option<Third>) -> (Run, Run, u64) {
    let hub = InProcessHub::new();
    let c_bus = hub.endpoint("controller");
    let r_bus = hub.endpoint("robot");
    let mut f_bus = hub.endpoint("third");
    let done = AtomicBool::new(false);
    std::thread::scope(|s| {
        let flooder = s.spawn(|| third.map_or(0, |f| f(&mut f_bus, &done)));
        let stop = StopOnDrop(&done);
        let c = s.spawn(|| run_node(db, "controller", c_bus, mode, duration, dir));
        let r = s.spawn(|| run_node(db, "robot", r_bus, mode, duration, dir));
        let (c, r) = (c.join().unwrap(), r.join().unwrap());
        drop(stop);
        (c.unwrap(), r.unwrap(), flooder.join().unwrap())
    })
}

/// Sets the flag when dropped, also while a panic unwinds: a third node stops when a node's
/// thread failed, so the scope's join does not wait for it forever (a hang instead of a failure).
struct StopOnDrop<'a>(&'a AtomicBool);

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

#[test]
fn replayed_old_frames_change_nothing_and_are_never_taken() {
    // Criterion (issue 14 §1): one cycle's frames replayed for the rest of the run, and a whole
    // earlier capture replayed in a loop, leave both logs bit-identical to a clean run; every
    // message is taken exactly once per cycle, so no replayed frame was used.
    let db = Database::hexapod();
    let dir = tempfile::tempdir().unwrap();
    let capture = std::sync::Mutex::new(Vec::<Frame>::new());
    let record = |bus: &mut InProcessBus, done: &AtomicBool| {
        while !done.load(Ordering::Relaxed) {
            if let Ok(Some(r)) = bus.recv(Some(Duration::from_millis(1))) {
                capture.lock().unwrap().push(r.frame);
            }
        }
        0
    };
    let (c0, r0, _) = pair_with(&db, Mode::Lockstep, 2.0, dir.path(), Some(&record));
    let capture = capture.into_inner().unwrap();
    // the capture's cycles 100-199 (the replayed run lasts 1 s: frames from its future)
    let late: Vec<Frame> = {
        let mut seen: HashMap<u32, usize> = HashMap::new();
        capture
            .iter()
            .filter(|f| {
                let n = seen.entry(f.id).or_default();
                *n += 1;
                *n > 100
            })
            .cloned()
            .collect()
    };
    // for each frame the pair sends, one copy of a cycle-5 frame and one frame of the capture's
    // future: a rate tied to the pair's traffic (a real bus's bit rate ties a flood's), so the
    // count does not depend on how the threads are scheduled
    let replay = |bus: &mut InProcessBus, done: &AtomicBool| {
        let mut cycle5: HashMap<u32, Frame> = HashMap::new();
        let mut n = 0u64;
        while !done.load(Ordering::Relaxed) {
            let Ok(Some(r)) = bus.recv(Some(Duration::from_millis(1))) else { continue };
            let m = db.message_index(r.frame.id, r.frame.extended).map(|m| &db.messages[m]);
            if let Some(m) = m
                && codec::peek_counter(m, &r.frame.data) == Ok(5)
            {
                cycle5.entry(r.frame.id).or_insert(r.frame);
            }
            if let Some(f) = cycle5.values().nth(n as usize % cycle5.len().max(1)) {
                bus.send(f).unwrap();
            }
            bus.send(&late[n as usize % late.len()]).unwrap();
            n += 1;
        }
        n
    };
    let (c1, r1, sent) = pair_with(&db, Mode::Lockstep, 1.0, dir.path(), Some(&replay));
    assert!(sent > 1000, "replayed only {sent} frames");
    for (a, b) in [(&c0.log, &c1.log), (&r0.log, &r1.log)] {
        for (name, col) in &b.cols {
            // the last row of the shorter run has no inputs (its output-only cycle)
            let clean = &a.col(name)[..col.len() - 1];
            assert!(col.iter().zip(clean).all(|(x, y)| x.to_bits() == y.to_bits()), "{name} changed by the replays");
        }
    }
    // The replays reached each node while it ran: at least one rejected as stale per cycle on
    // average. How many arrive before a node stops depends on how far the replaying thread lags
    // the pair (measured 2026-12-25: 1270-2190 alone, 930 beside the other tests of this file
    // under load), so the bound is one per cycle, not a figure of one run.
    for s in [&c1.summary, &r1.summary] {
        assert!(s.messages.values().all(|m| m.accepted == 100), "{s:?}");
        let stale: u64 = s.messages.values().map(|m| m.stale_counter).sum();
        assert!(stale >= s.cycles && s.cycle_mismatches == 0 && s.watchdog_fault_periods == 0, "{s:?}");
    }
}

/// Unrelated and corrupted frames, four for each frame the pair sends (a rate tied to the pair's
/// traffic, as a real bus's bit rate ties a flood's): unknown IDs, frames of the bus with a bit
/// flipped, wrong lengths, and valid frames replayed (stale or repeated). Returns the number
/// sent.
fn flood_frames(db: &Database, bus: &mut InProcessBus, done: &AtomicBool) -> u64 {
    let classic = db.layout(Layout::Classic);
    let mut seen: HashMap<u32, Vec<Vec<u8>>> = HashMap::new();
    let mut n = 0u64;
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    while !done.load(Ordering::Relaxed) {
        let Ok(Some(r)) = bus.recv(Some(Duration::from_millis(1))) else { continue };
        let list = seen.entry(r.frame.id).or_default();
        list.push(r.frame.data);
        if list.len() > 8 {
            list.remove(0);
        }
        for _ in 0..4 {
            let m = &db.messages[classic[rng.index(classic.len())]];
            if let Some(frame) = bad_frame(m.id, seen.get(&m.id).map(Vec::as_slice), &mut rng) {
                bus.send(&frame).unwrap();
                n += 1;
            }
        }
    }
    n
}

/// One unrelated or corrupted frame for message `id`, from its last frames on the bus `seen`
/// (`None` when the kind drawn needs them and none were seen).
fn bad_frame(id: u32, seen: Option<&[Vec<u8>]>, rng: &mut Rng) -> Option<Frame> {
    let frame = |id, data| Frame { id, extended: false, fd: false, data };
    match rng.index(4) {
        0 => Some(frame(0x700 + rng.index(0xFF) as u32, vec![0xAB; 8])),
        // a frame of the bus with one bit flipped: whatever cycle the receiver takes it for, the
        // CRC over the cycle and the payload fails (CRC-8 catches every error of up to 2 bits in
        // these 16 bytes, and a flipped counter bit changes the cycle by one bit)
        1 => seen.map(|l| {
            let mut d = l[rng.index(l.len())].clone();
            let bit = rng.index(8 * d.len());
            d[bit / 8] ^= 1 << (bit % 8);
            frame(id, d)
        }),
        2 => Some(frame(id, vec![0; rng.index(8)])),
        // a replay of one of the last 8 frames of that ID: repeated or stale counter
        _ => seen.map(|l| frame(id, l[rng.index(l.len())].clone())),
    }
}

#[test]
fn lockstep_exchanges_exactly_the_dbc_quantised_values() {
    let db = Database::hexapod();
    let dir = tempfile::tempdir().unwrap();
    let (c, r, _) = pair(&db, Mode::Lockstep, 2.0, dir.path(), false);
    assert_eq!(c.summary.cycles, 200);
    assert_eq!(r.summary.cycles, 200);
    // nothing rejected but copies of the start-up frames (if one node was ready first)
    for (me, other) in [(&c.summary, &r.summary), (&r.summary, &c.summary)] {
        let copies: u64 = me.messages.values().map(|m| m.repeated_counter + m.stale_counter).sum();
        assert_eq!(me.rejected_total, copies, "{me:?}");
        assert!(copies <= 2 * other.startup_repeats * me.messages.len() as u64, "{me:?}");
    }
    assert_eq!(r.summary.watchdog_fault_periods, 0);
    assert_eq!(c.log.rows, 201);
    let classic = db.layout(Layout::Classic);
    let q = |sig: &str, x: f64| {
        let (m, s) = db.find_signal(&classic, sig).unwrap();
        codec::quantize(&db.messages[m].signals[s], x).unwrap()
    };
    common::assert_exchanged(
        &c,
        &r,
        200,
        |i, j, x| q(&format!("leg{i}_{j}_current"), x),
        |i, j, x| q(&format!("leg{i}_{j}_angle"), x),
        q,
    );
    // the robot did something: the feet carry the body and the currents are not all zero
    let force: f64 = (1..=6).map(|i| r.log.col(&format!("leg[{i}].foot.force"))[150]).sum();
    assert!((force - 24.9 * 9.81).abs() < 30.0, "total foot force {force} N");
    assert!(r.log.col("leg[1].thigh.current").iter().take(200).any(|&x| x != 0.0));
}

#[test]
fn a_flood_of_corrupted_and_unrelated_frames_changes_nothing_and_is_counted() {
    let db = Database::hexapod();
    let dir = tempfile::tempdir().unwrap();
    let (c0, r0, _) = pair(&db, Mode::Lockstep, 1.0, dir.path(), false);
    let dir2 = tempfile::tempdir().unwrap();
    let (c1, r1, sent) = pair(&db, Mode::Lockstep, 1.0, dir2.path(), true);
    assert!(sent > 1000, "flood sent only {sent} frames");
    for (a, b) in [(&c0.log, &c1.log), (&r0.log, &r1.log)] {
        for (name, col) in &a.cols {
            let other = b.col(name);
            assert!(col.iter().zip(other).all(|(x, y)| x.to_bits() == y.to_bits()), "{name} differs under the flood");
        }
    }
    for s in [&c1.summary, &r1.summary] {
        // The corrupted and replayed frames are copies of frames of earlier cycles: the counter
        // and the order of the cycle (heartbeat first) reject them before their checksum is
        // looked at, so they count as stale, repeated or without freshness, not as bad checksums
        // (the checksum itself: codec's tests, every single-bit error).
        let len: u64 = s.messages.values().map(|m| m.wrong_length).sum();
        let ctr: u64 = s.messages.values().map(|m| m.repeated_counter + m.stale_counter + m.no_freshness).sum();
        assert!(len > 0 && ctr > 0 && s.unknown_id > 0, "{s:?}");
        assert_eq!(s.messages.values().map(|m| m.accepted).sum::<u64>(), 100 * s.messages.len() as u64, "{s:?}");
    }
}

/// A node alone on a bus that a flood keeps busy beyond what it can take in (the in-process bus
/// has no bit rate), run on a thread of its own: the result, or a failure if the run does not
/// end within `limit` (a hang).
fn alone_under_a_flood(role: &'static str, pace: Pace, limit: Duration) -> (Result<Run, String>, u64) {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let db = Database::hexapod();
        let dir = tempfile::tempdir().unwrap();
        let hub = InProcessHub::new();
        let bus = hub.endpoint(role);
        let mut f_bus = hub.endpoint("flood");
        let done = AtomicBool::new(false);
        let classic = db.layout(Layout::Classic);
        let out = std::thread::scope(|s| {
            let flood = s.spawn(|| {
                let mut rng = Rng(1);
                let mut n = 0u64;
                while !done.load(Ordering::Relaxed) {
                    let id = db.messages[classic[rng.index(classic.len())]].id;
                    if let Some(f) = bad_frame(id, None, &mut rng) {
                        f_bus.send(&f).unwrap();
                        n += 1;
                    }
                }
                n
            });
            let stop = StopOnDrop(&done);
            let text = if role == "controller" { mapping::CONTROLLER_MAPPING } else { mapping::ROBOT_MAPPING };
            let run = common::run_paced(&db, role, text, bus, pace, dir.path());
            drop(stop);
            (run, flood.join().unwrap())
        });
        let _ = tx.send(out);
    });
    rx.recv_timeout(limit).unwrap_or_else(|_| panic!("the {role} node under a flood did not end within {limit:?}"))
}

#[test]
fn a_flood_cannot_keep_a_lockstep_node_waiting_past_its_timeout() {
    // Criterion (the standard's "no call hangs"): a lockstep controller whose peer never comes
    // fails with the no-set error after its timeout (0.5 s), although frames keep arriving faster
    // than it takes them in. 60 s is only the bound past which the test calls it a hang.
    let pace = Pace { timeout: Duration::from_millis(500), ..Pace::new(Mode::Lockstep, 1.0) };
    let (run, sent) = alone_under_a_flood("controller", pace, Duration::from_secs(60));
    let err = run.err().expect("no peer: the run must fail");
    assert!(err.contains("no complete set of frames within 0.500 s"), "{err}");
    assert!(sent > 0);
}

#[test]
fn a_flood_cannot_keep_a_realtime_node_from_its_ticks() {
    // Criterion: a real-time robot alone under a flood it cannot keep up with runs its 30 cycles
    // and ends (taking in each tick only what had arrived by then), having counted the flood.
    let pace = Pace::new(Mode::Realtime, 0.3);
    let (run, sent) = alone_under_a_flood("robot", pace, Duration::from_secs(60));
    let run = run.expect("the robot rides out a missing controller");
    assert_eq!(run.summary.cycles, 30);
    let bad: u64 = run.summary.messages.values().map(|m| m.wrong_length + m.repeated_counter + m.stale_counter).sum();
    assert!(run.summary.unknown_id > 0 && bad > 0 && sent > 0, "{:?}", run.summary);
}
