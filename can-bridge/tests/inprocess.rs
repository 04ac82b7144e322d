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

fn pair(db: &Database, mode: Mode, duration: f64, dir: &Path, flood: bool) -> (Run, Run, u64) {
    let hub = InProcessHub::new();
    let c_bus = hub.endpoint("controller");
    let r_bus = hub.endpoint("robot");
    let mut f_bus = hub.endpoint("flood");
    let done = AtomicBool::new(false);
    std::thread::scope(|s| {
        let flooder = s.spawn(|| if flood { flood_frames(db, &mut f_bus, &done) } else { 0 });
        let c = s.spawn(|| run_node(db, "controller", c_bus, mode, duration, dir));
        let r = s.spawn(|| run_node(db, "robot", r_bus, mode, duration, dir));
        let (c, r) = (c.join().unwrap(), r.join().unwrap());
        done.store(true, Ordering::Relaxed);
        (c.unwrap(), r.unwrap(), flooder.join().unwrap())
    })
}

/// Unrelated and corrupted frames as fast as they go: unknown IDs, bad checksums, wrong lengths,
/// and valid frames replayed with stale or repeated counters. Returns the number sent.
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
            1 => {
                let mut d: Vec<u8> = (0..8).map(|_| next() as u8).collect();
                // make sure the checksum is wrong
                if can_bridge::e2e::crc_ok(m, &d) {
                    d[7] ^= 1;
                }
                Frame { id: m.id, extended: false, fd: false, data: d }
            }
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
    for k in 0..200 {
        for i in 1..=6 {
            for j in ["rotating", "thigh", "shank"] {
                let name = format!("leg[{i}].{j}.current");
                assert_eq!(
                    r.log.col(&name)[k],
                    q(&format!("leg{i}_{j}_current"), c.log.col(&name)[k]),
                    "{name} row {k}"
                );
                let name = format!("leg[{i}].{j}.angle");
                assert_eq!(c.log.col(&name)[k], q(&format!("leg{i}_{j}_angle"), r.log.col(&name)[k]), "{name} row {k}");
            }
        }
        for s in ["pitch", "roll", "height", "x", "y", "yaw"] {
            let name = format!("body.{s}");
            assert_eq!(c.log.col(&name)[k], q(s, r.log.col(&name)[k]), "{name} row {k}");
        }
    }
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
        let bad: u64 = s.messages.values().map(|m| m.bad_checksum).sum();
        let len: u64 = s.messages.values().map(|m| m.wrong_length).sum();
        let ctr: u64 = s.messages.values().map(|m| m.repeated_counter + m.stale_counter).sum();
        assert!(bad > 0 && len > 0 && ctr > 0 && s.unknown_id > 0, "{s:?}");
    }
}
