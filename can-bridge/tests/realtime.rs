//! Real-time mode, in a test binary of its own so that no other test shares the 2 cores with it
//! (the pacing is by the wall clock): both hexapod roles over the in-process bus. The tests of
//! this binary take [`ONE_AT_A_TIME`], so they do not share the cores with each other either.

mod common;

use can_bridge::bus::InProcessHub;
use can_bridge::dbc::Database;
use can_bridge::mapping;
use can_bridge::pacing::Mode;
use common::{run_node, run_node_with};

/// Held by each test for its whole run (the test harness runs tests on parallel threads).
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

#[test]
fn the_drivers_trip_within_two_periods_when_the_controller_stops() {
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let db = Database::hexapod();
    let dir = tempfile::tempdir().unwrap();
    let hub = InProcessHub::new();
    let (c_bus, r_bus) = (hub.endpoint("controller"), hub.endpoint("robot"));
    let (c, r) = std::thread::scope(|s| {
        let c = s.spawn(|| run_node(&db, "controller", c_bus, Mode::Realtime, 1.0, dir.path()));
        let r = s.spawn(|| run_node(&db, "robot", r_bus, Mode::Realtime, 2.0, dir.path()));
        (c.join().unwrap().unwrap(), r.join().unwrap().unwrap())
    });
    assert_eq!(c.summary.cycles, 100);
    let fault = r.log.col("driver.watchdog_fault");
    let first = fault.iter().position(|&f| f == 1.0).expect("the watchdog tripped");
    let missed = r.log.col("driver.missed_periods");
    // the last period with a valid command set, then at most 2 periods to the fault
    let last_ok = missed[..first].iter().rposition(|&m| m == 0.0).unwrap();
    assert!(first - last_ok <= 2, "fault at row {first}, last command at row {last_ok}");
    assert!(last_ok >= 90, "the controller ran 100 cycles, commands stopped at robot row {last_ok}");
    for (k, &f) in fault.iter().enumerate().take(fault.len() - 1).skip(first) {
        assert_eq!(f, 1.0, "row {k}");
        for i in 1..=6 {
            for j in ["rotating", "thigh", "shank"] {
                assert_eq!(r.log.col(&format!("leg[{i}].{j}.current"))[k], 0.0, "row {k}");
            }
        }
    }
    assert_eq!(r.summary.first_watchdog_fault_cycle, Some(first as u64));
    let t = r.summary.timing.as_ref().unwrap();
    assert!(t.latency_samples > 50, "{t:?}");
}

#[test]
fn canopen_drives_fault_within_two_periods_when_the_master_stops() {
    // Criterion: with --drives canopen in real time the master starts the drives (SDO, NMT)
    // while the robot already runs, then 100 cycles of RPDOs and SYNCs without a missed
    // period; when it stops, the drives fault within 2 periods (EMCY) at zero current.
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let db = Database::hexapod();
    let dir = tempfile::tempdir().unwrap();
    let hub = InProcessHub::new();
    let (c_bus, r_bus) = (hub.endpoint("controller"), hub.endpoint("robot"));
    let (c, r) = std::thread::scope(|s| {
        let r = s.spawn(|| {
            run_node_with(&db, "robot", mapping::ROBOT_CANOPEN_MAPPING, r_bus, Mode::Realtime, 2.0, dir.path())
        });
        let c = s.spawn(|| {
            run_node_with(
                &db,
                "controller",
                mapping::CONTROLLER_CANOPEN_MAPPING,
                c_bus,
                Mode::Realtime,
                1.0,
                dir.path(),
            )
        });
        (c.join().unwrap().unwrap(), r.join().unwrap().unwrap())
    });
    assert_eq!(c.summary.cycles, 100);
    let mc = c.summary.canopen.as_ref().unwrap();
    assert_eq!((mc.emergencies, mc.fault_statuswords), (0, 0), "{mc:?}");
    let fault = r.log.col("driver.watchdog_fault");
    let first = fault.iter().position(|&f| f == 1.0).expect("the watchdog tripped");
    let missed = r.log.col("driver.missed_periods");
    let last_ok = missed[..first].iter().rposition(|&m| m == 0.0).unwrap();
    assert!(first - last_ok <= 2, "fault at row {first}, last RPDO at row {last_ok}");
    let co = r.summary.canopen.as_ref().unwrap();
    assert!(co.syncs >= 95 && co.emergencies >= 18, "{co:?}");
    for (k, &f) in fault.iter().enumerate().take(fault.len() - 1).skip(first) {
        assert_eq!(f, 1.0, "row {k}");
        assert_eq!(r.log.col("leg[1].thigh.current")[k], 0.0, "row {k}");
    }
    // before the fault, the drives applied the controller's currents
    assert!(r.log.col("leg[1].thigh.current")[..first].iter().any(|&x| x != 0.0));
}
