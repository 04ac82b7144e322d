//! `--drives canopen` with the real FMUs on the in-process bus: the pair in lockstep exchanges
//! exactly the drive objects' quantised values; the robot's drives against a master written
//! here frame by frame (not the bridge's): start-up by SDO, the watchdog's fault with its EMCY,
//! the fault reset.

mod common;

use std::time::{Duration, Instant};

use can_bridge::bus::{Bus, Frame, InProcessBus, InProcessHub};
use can_bridge::codec;
use can_bridge::dbc::{Database, Layout};
use can_bridge::mapping;
use can_bridge::pacing::Mode;
use common::run_node_with;

fn pair(db: &Database, duration: f64, dir: &std::path::Path) -> (common::Run, common::Run) {
    let hub = InProcessHub::new();
    let (c_bus, r_bus) = (hub.endpoint("controller"), hub.endpoint("robot"));
    std::thread::scope(|s| {
        let c = s.spawn(|| {
            run_node_with(db, "controller", mapping::CONTROLLER_CANOPEN_MAPPING, c_bus, Mode::Lockstep, duration, dir)
        });
        let r = s
            .spawn(|| run_node_with(db, "robot", mapping::ROBOT_CANOPEN_MAPPING, r_bus, Mode::Lockstep, duration, dir));
        (c.join().unwrap().unwrap(), r.join().unwrap().unwrap())
    })
}

#[test]
fn lockstep_exchanges_exactly_the_drive_objects_quantised_values() {
    // Criterion: what each side's FMU gets is the other side's value through the objects'
    // quantisation (target torque: 10 mA, limited to the 10 A of 0x6072; position actual: 1e-5
    // rad) and the CO_ messages' DBC quantisation, bit for bit, every cycle; every SYNC taken,
    // none missed, no EMCY, no watchdog fault.
    let db = Database::hexapod();
    let dir = tempfile::tempdir().unwrap();
    let (c, r) = pair(&db, 2.0, dir.path());
    assert_eq!((c.summary.cycles, r.summary.cycles), (200, 200));
    let co = r.summary.canopen.as_ref().expect("the robot's CANopen counts");
    assert_eq!((co.syncs, co.stale_syncs, co.missed_syncs, co.emergencies), (200, 0, 0, 0), "{co:?}");
    assert_eq!(co.rpdos, 200 * 18);
    let mc = c.summary.canopen.as_ref().expect("the master's counts");
    assert_eq!((mc.emergencies, mc.fault_statuswords, mc.bad_pdo_length), (0, 0, 0), "{mc:?}");
    // 0x1019, 0x6060; RPDO1 and TPDO1 mapped (COB-ID invalid, count 0, 2 or 3 entries, count,
    // COB-ID valid, the transmission type read); three controlword writes with their
    // statusword reads; the position actual read
    assert_eq!(mc.sdo_requests, 18 * (2 + 7 + 8 + 6 + 1));
    assert_eq!(r.summary.watchdog_fault_periods, 0);
    // nothing rejected but copies of the robot's start-up frames
    let copies: u64 = c.summary.messages.values().map(|m| m.repeated_counter + m.stale_counter).sum();
    assert_eq!(c.summary.rejected_total, copies, "{:?}", c.summary);
    assert!(copies <= 2 * r.summary.startup_repeats * 6, "{:?}", c.summary);
    let current = |x: f64| {
        let raw = x / 0.01;
        (raw.signum() * (raw.abs() + 0.5).floor()).clamp(-1000.0, 1000.0) * 0.01
    };
    let angle = |x: f64| (x / 1e-5).round() * 1e-5;
    let co_msgs = db.layout(Layout::CanOpen);
    let q = |sig: &str, x: f64| {
        let (m, s) = db.find_signal(&co_msgs, sig).unwrap();
        codec::quantize(&db.messages[m].signals[s], x).unwrap()
    };
    common::assert_exchanged(&c, &r, 200, |_, _, x| current(x), |_, _, x| angle(x), q);
    let force: f64 = (1..=6).map(|i| r.log.col(&format!("leg[{i}].foot.force"))[150]).sum();
    assert!((force - 24.9 * 9.81).abs() < 30.0, "total foot force {force} N");
    assert!(r.log.col("leg[1].thigh.current").iter().take(200).any(|&x| x != 0.0));
}

/// A master written frame by frame.
struct TestMaster {
    bus: InProcessBus,
    emcy: Vec<(u32, Vec<u8>)>,
}

impl TestMaster {
    fn send(&mut self, id: u32, data: &[u8]) {
        self.bus.send(&Frame { id, extended: false, fd: false, data: data.to_vec() }).unwrap();
    }

    /// The next frame with an identifier in `ids` (EMCY frames are kept on the way).
    fn expect(&mut self, ids: impl Fn(u32) -> bool) -> Frame {
        let deadline = Instant::now() + Duration::from_secs(20);
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            assert!(!left.is_zero(), "no frame in time");
            if let Some(r) = self.bus.recv(Some(left)).unwrap() {
                if (0x81..=0x92).contains(&r.frame.id) {
                    self.emcy.push((r.frame.id, r.frame.data.clone()));
                }
                if ids(r.frame.id) {
                    return r.frame;
                }
            }
        }
    }

    fn sdo_write_controlword(&mut self, node: u32, cw: u16) {
        let c = cw.to_le_bytes();
        self.send(0x600 + node, &[0x2B, 0x40, 0x60, 0, c[0], c[1], 0, 0]);
        let r = self.expect(|id| id == 0x580 + node);
        assert_eq!(r.data[0], 0x60, "download confirmed");
    }

    /// One cycle: RPDOs (when `cw` is given) and a SYNC without counter; returns the statuswords.
    fn cycle(&mut self, cw: Option<u16>, target: i16) -> Vec<u16> {
        if let Some(cw) = cw {
            for n in 1..=18u32 {
                let (c, t) = (cw.to_le_bytes(), target.to_le_bytes());
                self.send(0x200 + n, &[c[0], c[1], t[0], t[1]]);
            }
        }
        self.send(0x080, &[]);
        let mut sw = vec![0u16; 18];
        for _ in 0..18 {
            let f = self.expect(|id| (0x181..=0x192).contains(&id));
            sw[(f.id - 0x181) as usize] = u16::from_le_bytes([f.data[0], f.data[1]]);
        }
        sw
    }
}

#[test]
fn the_drives_fault_on_missing_rpdos_with_an_emcy_and_come_back_after_a_fault_reset() {
    // Criterion (CiA 402 / 301 as the drive's docs say): enabled by SDO, the drives apply 1 A;
    // RPDOs stop at cycle 40: cycle 40 holds 1 A (one missed period), at cycle 41 every drive
    // faults (statusword fault, EMCY 0x8250 with error register 0x11), zero current; RPDOs
    // coming back do not restart them; a fault reset (cycle 50), shutdown (51) and enable
    // operation (52) do, with an EMCY "error reset" (code 0) at 50.
    let db = Database::hexapod();
    let dir = tempfile::tempdir().unwrap();
    let hub = InProcessHub::new();
    let r_bus = hub.endpoint("robot");
    let mut m = TestMaster { bus: hub.endpoint("master"), emcy: Vec::new() };
    let run = std::thread::scope(|s| {
        let robot = s.spawn(|| {
            run_node_with(&db, "robot", mapping::ROBOT_CANOPEN_MAPPING, r_bus, Mode::Lockstep, 0.8, dir.path())
        });
        let mut booted = 0;
        while booted < 18 {
            let f = m.expect(|id| (0x701..=0x712).contains(&id));
            booted += usize::from(f.data == [0]);
        }
        for n in 1..=18 {
            for cw in [0x06, 0x07, 0x0F] {
                m.sdo_write_controlword(n, cw);
            }
        }
        m.send(0x000, &[0x01, 0]);
        let mut states = Vec::new();
        for k in 0..80 {
            let cw = match k {
                40..50 => None,
                50 => Some(0x80),
                51 => Some(0x06),
                _ => Some(0x0F),
            };
            states.push(m.cycle(cw, 100));
        }
        (robot.join().unwrap().unwrap(), states)
    });
    let (r, states) = run;
    let cur = r.log.col("leg[3].shank.current");
    for k in 0..80 {
        let expected = match k {
            0..=40 | 52.. => 1.0,
            _ => 0.0,
        };
        assert_eq!(cur[k], expected, "cycle {k}");
        let fault = (41..50).contains(&k);
        assert_eq!(states[k].iter().all(|&sw| sw & 0x4F == 0x08), fault, "cycle {k}: {:04x?}", states[k]);
        if !fault && !(50..52).contains(&k) {
            assert!(states[k].iter().all(|&sw| sw & 0x6F == 0x27), "cycle {k}: {:04x?}", states[k]);
        }
    }
    let faults: Vec<_> = m.emcy.iter().filter(|(_, d)| d[..3] == [0x50, 0x82, 0x11]).collect();
    let resets: Vec<_> = m.emcy.iter().filter(|(_, d)| d[..2] == [0, 0]).collect();
    assert_eq!((faults.len(), resets.len(), m.emcy.len()), (18, 18, 36), "{:?}", m.emcy);
    assert_eq!(r.summary.first_watchdog_fault_cycle, Some(41));
    assert_eq!(r.summary.watchdog_fault_periods, 9);
}
