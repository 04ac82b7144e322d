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
use can_bridge::pacing::Mode;
use common::{Run, run_node};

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
        let c = s.spawn(|| run_node(db, "controller", c_bus, mode, duration, dir));
        let r = s.spawn(|| run_node(db, "robot", r_bus, mode, duration, dir));
        let (c, r) = (c.join().unwrap(), r.join().unwrap());
        done.store(true, Ordering::Relaxed);
        (c.unwrap(), r.unwrap(), flooder.join().unwrap())
    })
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
    let replay = |bus: &mut InProcessBus, done: &AtomicBool| {
        let mut cycle5: HashMap<u32, Frame> = HashMap::new();
        let mut n = 0u64;
        while !done.load(Ordering::Relaxed) {
            while let Ok(Some(r)) = bus.recv(Some(Duration::ZERO)) {
                let m = db.message_index(r.frame.id, r.frame.extended).map(|m| &db.messages[m]);
                if let Some(m) = m
                    && codec::peek_counter(m, &r.frame.data) == Ok(5)
                {
                    cycle5.entry(r.frame.id).or_insert(r.frame);
                }
            }
            if let Some(f) = cycle5.values().nth(n as usize % cycle5.len().max(1)) {
                bus.send(f).unwrap();
            }
            bus.send(&late[n as usize % late.len()]).unwrap();
            n += 1;
            if n.is_multiple_of(64) {
                std::thread::yield_now();
            }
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
    for s in [&c1.summary, &r1.summary] {
        assert!(s.messages.values().all(|m| m.accepted == 100), "{s:?}");
        let stale: u64 = s.messages.values().map(|m| m.stale_counter).sum();
        assert!(stale > 1000 && s.cycle_mismatches == 0 && s.watchdog_fault_periods == 0, "{s:?}");
    }
}

/// Unrelated and corrupted frames as fast as they go: unknown IDs, frames of the bus with a bit
/// flipped, wrong lengths, and valid frames replayed (stale or repeated). Returns the number
/// sent.
fn flood_frames(db: &Database, bus: &mut InProcessBus, done: &AtomicBool) -> u64 {
    let classic = db.layout(Layout::Classic);
    let mut seen: HashMap<u32, Vec<Vec<u8>>> = HashMap::new();
    let mut n = 0u64;
    let mut rng = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        rng
    };
    while !done.load(Ordering::Relaxed) {
        // watch the bus for frames to replay
        while let Ok(Some(r)) = bus.recv(Some(Duration::ZERO)) {
            let list = seen.entry(r.frame.id).or_default();
            list.push(r.frame.data);
            if list.len() > 8 {
                list.remove(0);
            }
        }
        let m = &db.messages[classic[(next() % classic.len() as u64) as usize]];
        let frame = match next() % 4 {
            0 => Frame { id: 0x700 + (next() % 0xFF) as u32, extended: false, fd: false, data: vec![0xAB; 8] },
            1 => match seen.get(&m.id) {
                // a frame of the bus with one bit flipped: whatever cycle the receiver takes it
                // for, the CRC over the cycle and the payload fails (CRC-8 catches every error
                // of up to 2 bits in these 16 bytes, and a flipped counter bit changes the
                // cycle by one bit)
                Some(l) => {
                    let mut d = l[(next() % l.len() as u64) as usize].clone();
                    let bit = (next() % (8 * d.len() as u64)) as usize;
                    d[bit / 8] ^= 1 << (bit % 8);
                    Frame { id: m.id, extended: false, fd: false, data: d }
                }
                None => continue,
            },
            2 => Frame { id: m.id, extended: false, fd: false, data: vec![0; (next() % 8) as usize] },
            _ => match seen.get(&m.id) {
                // a replay of one of the last 8 frames of that ID: repeated or stale counter
                Some(l) => {
                    Frame { id: m.id, extended: false, fd: false, data: l[(next() % l.len() as u64) as usize].clone() }
                }
                None => continue,
            },
        };
        bus.send(&frame).unwrap();
        n += 1;
        if n.is_multiple_of(64) {
            std::thread::yield_now();
        }
    }
    n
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
