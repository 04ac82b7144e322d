//! The two hexapod roles against each other without FMUs: their own signals go through the real
//! encoding, bus and receive checks (the shipped mappings and DBC), cycle by cycle as lockstep
//! runs them.

use std::cell::Cell;
use std::time::Duration;

use can_bridge::bus::InProcessHub;
use can_bridge::dbc::Database;
use can_bridge::drive_fault::OnDriveFault;
use can_bridge::mapping::{self, Direction, DriverConfig, Mapping, Resolved, VarKind, Variable};
use can_bridge::protocol;
use can_bridge::role::{ControllerRole, Inputs, MissingSet, RobotRole, Role};
use can_bridge::sensor_loss::SensorLoss;
use can_bridge::stats::Summary;
use can_bridge::transport::{Freshness, RxSet, RxSignal, Transport};

fn resolve(db: &Database, text: &str) -> Resolved {
    let m = Mapping::parse(text, "shipped").unwrap();
    // every name is a variable of the right causality, each its own value reference
    let next = Cell::new(0);
    let lookup = |name: &str, _: Direction| {
        next.set(next.get() + 1);
        Ok(Variable { name: name.to_owned(), vr: next.get(), kind: VarKind::Real })
    };
    Resolved::new(&m, db, &lookup).unwrap()
}

/// The set of cycle `k`, lockstep style: every message once, or nothing.
fn take(tp: &mut Transport, k: u64) -> RxSet {
    tp.inbox.set_cycle(k);
    tp.drain().unwrap();
    let complete = tp.inbox.all_queued();
    let slots = tp.inbox.take_oldest(complete);
    tp.rx_set(k, slots, complete, true, None, false).unwrap()
}

/// The two roles on one in-process bus, lockstep; the drivers' limit 10 A.
fn pair<'a>(
    db: &'a Database,
    c_res: &Resolved,
    r_res: &Resolved,
    watchdog_periods: u32,
) -> (Transport<'a>, Transport<'a>, ControllerRole, RobotRole) {
    let hub = InProcessHub::new();
    let c_tp = Transport::new(db, c_res, Box::new(hub.endpoint("c")), Freshness::Lockstep, None).unwrap();
    let r_tp = Transport::new(db, r_res, Box::new(hub.endpoint("r")), Freshness::Lockstep, None).unwrap();
    let c = ControllerRole::new(c_res, OnDriveFault::default(), SensorLoss::default()).unwrap();
    let r = RobotRole::new(r_res, DriverConfig { current_limit: 10.0, watchdog_periods }, false).unwrap();
    (c_tp, r_tp, c, r)
}

#[test]
fn heartbeat_drivers_and_status_between_the_roles() {
    let db = Database::hexapod();
    let (c_res, r_res) = (resolve(&db, mapping::CONTROLLER_MAPPING), resolve(&db, mapping::ROBOT_MAPPING));
    let (mut c_tp, mut r_tp, mut c, mut r) = pair(&db, &c_res, &r_res, 2);
    let (mut c_in, mut r_in) = (Inputs::new(c_res.rx.len()), Inputs::new(r_res.rx.len()));
    let sensor_cycle = RxSignal::role(&r_res, protocol::SENSOR_CYCLE).unwrap();
    // cycle 0..3: the controller commands 12 A on every joint (above the limit), the robot
    // sends encoder values 0.25 rad
    for k in 0..3 {
        c_tp.put_outputs(&vec![12.0; c_res.tx.len()]).unwrap();
        c.fill(k, true, &mut c_tp.outbox);
        c_tp.send(k).unwrap();
        r_tp.put_outputs(&vec![0.25; r_res.tx.len()]).unwrap();
        r.fill(k, true, &mut r_tp.outbox);
        r_tp.send(k).unwrap();

        let rx = take(&mut r_tp, k);
        assert!(rx.valid, "cycle {k}");
        // the heartbeat names the sensor set the commands were computed from: none yet, then k - 1
        let expected = if k == 0 { protocol::NO_SENSOR_CYCLE } else { (k - 1) as f64 };
        assert_eq!(rx.get(sensor_cycle), Some(expected), "cycle {k}");
        r.apply(k, &rx, &mut r_in);
        // limited to 10 A; every input is set
        assert!(r_in.values.iter().all(|&x| x == 10.0), "{:?}", r_in.values);
        assert_eq!(r_in.fresh().count(), r_res.rx.len());

        let rx = take(&mut c_tp, k);
        assert!(rx.valid, "cycle {k}");
        c.apply(k, &rx, &mut c_in);
        // encoder angles through the DBC quantisation (posture etc. too): all fed
        assert_eq!(c_in.fresh().count(), c_res.rx.len());
    }
    let mut s = Summary::default();
    r.summarize(&mut s);
    assert_eq!((s.cycle_mismatches, s.current_limited_periods, s.watchdog_fault_periods), (0, 3, 0));

    // the controller is gone: the robot rides out the missing sets and the watchdog trips on the
    // second missed period
    let missing = MissingSet { cycle: 3, waited: Duration::ZERO, messages: &["Heartbeat".to_string()], first: true };
    assert!(r.ride_out(&missing));
    for k in 3..5 {
        let rx = take(&mut r_tp, k);
        assert!(!rx.valid);
        r.apply(k, &rx, &mut r_in);
    }
    assert!(r_in.values.iter().all(|&x| x == 0.0));
    let mut s = Summary::default();
    r.summarize(&mut s);
    assert_eq!((s.watchdog_fault_periods, s.first_watchdog_fault_cycle), (1, Some(4)));
    let mut logged = Vec::new();
    r.log_values(&mut logged);
    // fault, disabled (the heartbeat's enable is missing: DBC), not limited, 2 missed periods
    assert_eq!(logged, [1.0, 1.0, 0.0, 2.0]);
    assert_eq!(r.log_columns().len(), logged.len());

    // the next status frames report the fault to the controller
    r_tp.put_outputs(&vec![0.25; r_res.tx.len()]).unwrap();
    r.fill(5, true, &mut r_tp.outbox);
    r_tp.send(5).unwrap();
    let rx = take(&mut c_tp, 5);
    assert!(rx.valid);
    c.apply(5, &rx, &mut c_in);
    let mut s = Summary::default();
    c.summarize(&mut s);
    assert_eq!(s.drivers_reported_fault, 1);
    // and a controller does not ride out a missing set: the run fails
    assert!(!c.ride_out(&missing));
}

/// The robot's side of one lockstep cycle `k`: its set, applied.
fn robot_cycle(r_tp: &mut Transport, r: &mut RobotRole, r_in: &mut Inputs, k: u64) -> RxSet {
    let rx = take(r_tp, k);
    r.apply(k, &rx, r_in);
    rx
}

#[test]
fn lockstep_resynchronises_after_a_controller_that_sends_one_cycle_late() {
    // Cycle 2's commands come only after the robot rode cycle 2 out (the controller stalled),
    // just before the controller's cycle 3. The robot never applies them in cycle 3: they are
    // counted as stale, cycle 2 is one missed period for the watchdog, and cycle 3 runs on the
    // controller's cycle-3 set, in step again.
    let db = Database::hexapod();
    let (c_res, r_res) = (resolve(&db, mapping::CONTROLLER_MAPPING), resolve(&db, mapping::ROBOT_MAPPING));
    let (mut c_tp, mut r_tp, mut c, mut r) = pair(&db, &c_res, &r_res, 3);
    let mut r_in = Inputs::new(r_res.rx.len());
    let mut send_commands = |k: u64, amps: f64| {
        c_tp.put_outputs(&vec![amps; c_res.tx.len()]).unwrap();
        c.fill(k, true, &mut c_tp.outbox);
        c_tp.send(k).unwrap();
    };
    for k in 0..2 {
        send_commands(k, 1.0 + k as f64);
        assert!(robot_cycle(&mut r_tp, &mut r, &mut r_in, k).valid);
        assert!(r_in.values.iter().all(|&x| x == 1.0 + k as f64));
    }
    // cycle 2: nothing came in time
    let rx = robot_cycle(&mut r_tp, &mut r, &mut r_in, 2);
    assert!(!rx.valid);
    // the late cycle-2 set and then the cycle-3 set
    send_commands(2, 3.0);
    send_commands(3, 4.0);
    let rx = robot_cycle(&mut r_tp, &mut r, &mut r_in, 3);
    assert!(rx.valid && rx.synchronous);
    assert!(r_in.values.iter().all(|&x| x == 4.0), "cycle 3 runs on cycle 3's commands: {:?}", r_in.values);
    let mut s = Summary::default();
    r_tp.inbox.summarize(&mut s);
    r.summarize(&mut s);
    let stale: u64 = s.messages.values().map(|m| m.stale_counter).sum();
    assert_eq!(stale, r_res.rx_messages.len() as u64, "every late frame is stale: {s:?}");
    assert_eq!(s.messages.values().map(|m| m.lost).sum::<u64>(), r_res.rx_messages.len() as u64);
    assert_eq!((s.cycle_mismatches, s.watchdog_fault_periods), (0, 0));
    // and in step from then on
    for k in 4..6 {
        send_commands(k, 5.0);
        assert!(robot_cycle(&mut r_tp, &mut r, &mut r_in, k).valid);
    }
}
