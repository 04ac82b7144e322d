//! Real-time mode, in a test binary of its own so that no other test shares the 2 cores with it
//! (the pacing is by the wall clock): both hexapod roles over the in-process bus. The tests of
//! this binary take [`ONE_AT_A_TIME`], so they do not share the cores with each other either.

mod common;

use can_bridge::bus::InProcessHub;
use can_bridge::dbc::Database;
use can_bridge::drive_fault::OnDriveFault;
use can_bridge::mapping;
use can_bridge::pacing::Mode;
use can_bridge::sensor_loss::{OnSensorLoss, SensorLoss};
use common::{Outage, Pace, run_paced};

/// Held by each test for its whole run (the test harness runs tests on parallel threads).
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

#[test]
fn a_controllers_end_disables_the_drivers_without_a_fault() {
    // Criterion: a controller whose run ends (1 s) while its robot runs on (2 s) disables its
    // drives with its last set (DBC: enable = 0; CANopen: controlword shutdown): the robot's
    // log shows no watchdog fault in any row, and from 10 rows after the controller's end on
    // every drive is disabled at zero current. Before, the drives faulted 2 periods after it.
    for canopen in [false, true] {
        let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
        let (c, r) = pair(canopen, 1.0, 2.0, std::time::Duration::ZERO);
        assert_eq!(c.summary.cycles, 100, "canopen {canopen}");
        assert_eq!(r.summary.first_watchdog_fault_cycle, None, "canopen {canopen}: {:?}", r.summary);
        // the robot saw the controller's last set, and ran on (no --end-with-controller)
        let ended = r.summary.controller_ended_at.expect("the controller's end was seen");
        assert!(ended >= 100 && !r.summary.ended_with_peer && r.summary.cycles == 200, "{:?}", r.summary);
        assert!(r.log.col("driver.watchdog_fault").iter().all(|&f| f == 0.0), "canopen {canopen}");
        let end = r.log.rows - 1;
        let disabled = r.log.col("driver.disabled");
        assert!((110..end).all(|k| disabled[k] == 1.0), "canopen {canopen}: disabled after the end");
        assert_eq!(rows_at_zero_current(&r, 110..end), end - 110, "canopen {canopen}");
        assert!(rows_at_zero_current(&r, 20..90) < 70, "canopen {canopen}: currents applied during the run");
    }
}

#[test]
fn the_drivers_trip_within_two_periods_when_the_controller_falls_silent() {
    // Criterion: with every frame of the controller lost from its 41st heartbeat (DBC) or SYNC
    // (CANopen) on, its last set (the disabling one) among them, the robot's drives fault
    // within 2 periods of the last valid command set, and stay at zero current to the end.
    for canopen in [false, true] {
        let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
        let (c, r) =
            outage(canopen, OnDriveFault::default(), OnSensorLoss::default(), 1.0, Lost::Controller, 41..u64::MAX);
        let (c, r) = (c.unwrap(), r.unwrap());
        let fault = r.log.col("driver.watchdog_fault");
        let first = fault.iter().position(|&f| f == 1.0).expect("the watchdog tripped");
        let missed = r.log.col("driver.missed_periods");
        // the last period with a valid command set, then at most 2 periods to the fault
        let last_ok = missed[..first].iter().rposition(|&m| m == 0.0).unwrap();
        assert!(first - last_ok <= 2, "canopen {canopen}: fault at row {first}, last command at row {last_ok}");
        // the controller's cycle 40 is the robot's 40 + its lead: the controller's clock starts
        // after its start-up (CANopen: boot-up and SDO configuration) and the robot's first
        // frames, so the lead is up to its start wait, and 5 periods either way for the two FMUs'
        // load times (the bound before the start waited)
        let lead = (c.summary.start_wait_s / 0.01).ceil() as usize;
        assert!(
            last_ok + 5 >= 40 && last_ok <= 40 + lead + 5,
            "canopen {canopen}: commands stopped at robot row {last_ok} (lead up to {lead})"
        );
        let end = r.log.rows - 1;
        assert!(fault[first..end].iter().all(|&f| f == 1.0), "canopen {canopen}: latched");
        assert_eq!(rows_at_zero_current(&r, first..end), end - first, "canopen {canopen}: zero current in fault");
        assert_eq!(r.summary.first_watchdog_fault_cycle, Some(first as u64), "canopen {canopen}");
        if canopen {
            let co = r.summary.canopen.as_ref().unwrap();
            assert!(co.emergencies >= 18, "an RPDO-timeout EMCY of each drive: {co:?}");
        } else {
            let t = r.summary.timing.as_ref().unwrap();
            assert!(t.latency_samples > 20, "{t:?}");
        }
    }
}

/// The shipped pair in real time over the in-process bus, the controller for `c_seconds` and
/// the robot for `r_seconds`, started `robot_after` after the controller.
fn pair(canopen: bool, c_seconds: f64, r_seconds: f64, robot_after: std::time::Duration) -> (common::Run, common::Run) {
    pair_paced(canopen, Pace::new(Mode::Realtime, c_seconds), Pace::new(Mode::Realtime, r_seconds), robot_after)
}

/// [`pair`] with each side's pacing.
fn pair_paced(canopen: bool, c: Pace, r: Pace, robot_after: std::time::Duration) -> (common::Run, common::Run) {
    let db = Database::hexapod();
    let dir = tempfile::tempdir().unwrap();
    let hub = InProcessHub::new();
    let (c_map, r_map) = maps(canopen);
    let (c_bus, r_bus) = (hub.endpoint("controller"), hub.endpoint("robot"));
    std::thread::scope(|s| {
        let c = s.spawn(|| run_paced(&db, "controller", c_map, c_bus, c, dir.path()));
        std::thread::sleep(robot_after);
        let r = s.spawn(|| run_paced(&db, "robot", r_map, r_bus, r, dir.path()));
        (c.join().unwrap().unwrap(), r.join().unwrap().unwrap())
    })
}

/// The shipped mappings of the controller and the robot.
fn maps(canopen: bool) -> (&'static str, &'static str) {
    if canopen {
        (mapping::CONTROLLER_CANOPEN_MAPPING, mapping::ROBOT_CANOPEN_MAPPING)
    } else {
        (mapping::CONTROLLER_MAPPING, mapping::ROBOT_MAPPING)
    }
}

/// An outage of five periods: from the 41st to the 45th trigger frame.
const FIVE: std::ops::Range<u64> = 41..46;

/// Whose frames an outage loses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Lost {
    Controller,
    Robot,
}

/// The pair in real time (the robot runs 0.1 s longer, so that it sees the controller's last
/// cycle) with one side's frames lost while its count of `trigger` frames is in `frames`
/// (`FIVE`: from the 41st to the 45th, five periods):
/// the controller's SYNC or heartbeat, so that the robot's drives fault at their watchdog's 2
/// periods; or the robot's driver status (DBC) or drive 1's TPDO1 (CANopen). The controller
/// answers by its policies `on_drive_fault` and `on_sensor_loss` (timeout: the default).
fn outage(
    canopen: bool,
    on_drive_fault: OnDriveFault,
    on_sensor_loss: OnSensorLoss,
    seconds: f64,
    lost: Lost,
    frames: std::ops::Range<u64>,
) -> (Result<common::Run, String>, Result<common::Run, String>) {
    let db = Database::hexapod();
    let dir = tempfile::tempdir().unwrap();
    let hub = InProcessHub::new();
    let id = |name| db.messages.iter().find(|m| m.name == name).expect("a message of the DBC").id;
    let (c_map, r_map) = maps(canopen);
    let (c_trigger, r_trigger) = if canopen { (0x080, 0x181) } else { (id("Heartbeat"), id("DriverStatus")) };
    let window = |side| if side == lost { frames.clone() } else { 0..0 };
    let c_bus = Outage::new(hub.endpoint("controller"), c_trigger, window(Lost::Controller));
    let r_bus = Outage::new(hub.endpoint("robot"), r_trigger, window(Lost::Robot));
    let sensor_loss = SensorLoss { policy: on_sensor_loss, ..SensorLoss::default() };
    let pace = |duration| Pace { on_drive_fault, sensor_loss, ..Pace::new(Mode::Realtime, duration) };
    std::thread::scope(|s| {
        let r = s.spawn(|| run_paced(&db, "robot", r_map, r_bus, pace(seconds + 0.1), dir.path()));
        let c = s.spawn(|| run_paced(&db, "controller", c_map, c_bus, pace(seconds), dir.path()));
        (c.join().unwrap(), r.join().unwrap())
    })
}

/// The robot's log rows in fault (the drives' watchdog), as runs [first, end).
fn fault_runs(r: &common::Run) -> Vec<(usize, usize)> {
    let fault = r.log.col("driver.watchdog_fault");
    let mut runs = Vec::new();
    for (k, &f) in fault.iter().enumerate() {
        match (f == 1.0, runs.last_mut()) {
            (true, Some((_, end))) if *end == k => *end = k + 1,
            (true, _) => runs.push((k, k + 1)),
            _ => {}
        }
    }
    runs
}

/// The robot's log rows in `rows` where all 18 currents are zero.
fn rows_at_zero_current(r: &common::Run, rows: std::ops::Range<usize>) -> usize {
    let currents: Vec<&[f64]> = (1..=6)
        .flat_map(|i| ["rotating", "thigh", "shank"].map(|j| r.log.col(&format!("leg[{i}].{j}.current"))))
        .collect();
    rows.filter(|&k| currents.iter().all(|c| c[k] == 0.0)).count()
}

#[test]
fn by_default_the_controller_stops_at_a_drive_fault_with_its_message() {
    // Criterion: --on-drive-fault stop (the default) ends the controller's run within 5 cycles
    // of the robot's fault (the status frame's way back), before cycle 60, with a message
    // naming the drivers, the cycle and the cause; the log and summary are the caller's.
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let (c, r) = outage(false, OnDriveFault::default(), OnSensorLoss::default(), 1.0, Lost::Controller, FIVE);
    let (c, r) = (c.unwrap(), r.unwrap());
    let f = c.summary.drive_faults.as_ref().expect("the controller's fault figures");
    let message = f.stopped_by.as_deref().expect("the run stopped at the fault");
    assert!(message.starts_with("fault of the motor drivers at cycle "), "{message}");
    assert!(message.contains("watchdog_fault") && message.contains("--on-drive-fault"), "{message}");
    let (first, _) = fault_runs(&r)[0];
    let seen = f.first_fault_cycle.unwrap();
    assert!(seen >= first as u64 && seen <= first as u64 + 5, "robot fault at {first}, seen at {seen}");
    assert_eq!(c.summary.cycles, seen, "no step on the fault");
    assert!(c.summary.cycles < 60, "{}", c.summary.cycles);
}

/// `--on-drive-fault reset` after the outage: `faults` faults, each acknowledged once and
/// recovered; the robot in fault once before the controller's end (it runs 10 cycles longer,
/// alone), for at most `rows` rows; the controller's 100 cycles all run, and after the recovery
/// the robot applies its currents again. Returns the controller's run. Without SYNC the
/// CANopen drives send no TPDO either, so their master also goes without its sensor values
/// for five periods: the outage is ridden out with `--on-sensor-loss continue`.
fn assert_reset_recovers(canopen: bool, faults: u64, rows: usize) -> common::Run {
    let (c, r) = outage(canopen, OnDriveFault::Reset, OnSensorLoss::Continue, 1.0, Lost::Controller, FIVE);
    let (c, r) = (c.unwrap(), r.unwrap());
    let f = c.summary.drive_faults.as_ref().unwrap();
    assert_eq!((f.faults, f.acknowledged, f.recovered, f.stopped_by.as_deref()), (faults, faults, faults, None));
    assert_eq!(c.summary.cycles, 100);
    let runs: Vec<_> = fault_runs(&r).into_iter().filter(|&(first, _)| first < 95).collect();
    assert_eq!(runs.len(), 1, "{runs:?}");
    let (first, end) = runs[0];
    assert!(end - first <= rows, "in fault for rows {first}..{end}");
    assert_eq!(rows_at_zero_current(&r, end + 2..90), 0, "the drives apply currents after the recovery");
    c
}

#[test]
fn with_reset_the_dbc_drivers_are_acknowledged_and_drive_again() {
    // Criterion: one fault of the drivers (one status for all), acknowledged once (enable = 0),
    // recovered within 5 cycles.
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    assert_reset_recovers(false, 1, 5);
}

#[test]
fn with_reset_the_canopen_master_walks_each_drive_back_to_operation_enabled() {
    // Criterion: each of the 18 drives faults once (EMCY 0x8250) and is fault-reset once, and
    // every one is back in operation enabled within 6 cycles (fault reset, shutdown, enable
    // operation, each confirmed by a TPDO1).
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let c = assert_reset_recovers(true, 18, 6);
    let co = c.summary.canopen.as_ref().unwrap();
    assert!(co.fault_statuswords >= 18 && co.emergencies >= 36, "a fault and an error reset EMCY each: {co:?}");
}

#[test]
fn with_continue_the_canopen_drives_stay_faulted_to_the_end() {
    // Criterion: the 18 faults are counted, none acknowledged; the drives stay in fault (zero
    // current) from the fault to the controller's last cycle, which all run.
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let (c, r) = outage(true, OnDriveFault::Continue, OnSensorLoss::Continue, 1.0, Lost::Controller, FIVE);
    let (c, r) = (c.unwrap(), r.unwrap());
    let f = c.summary.drive_faults.as_ref().unwrap();
    assert_eq!((f.faults, f.acknowledged, f.recovered, f.stopped_by.as_deref()), (18, 0, 0, None), "{f:?}");
    assert_eq!(c.summary.cycles, 100);
    let runs = fault_runs(&r);
    assert_eq!(runs.len(), 1, "{runs:?}");
    assert!(runs[0].1 >= 100, "{runs:?}");
    let (first, end) = (runs[0].0, runs[0].1.min(r.log.rows - 1));
    assert_eq!(rows_at_zero_current(&r, first..end), end - first, "zero currents in fault");
}

#[test]
fn with_continue_the_controller_counts_the_cycles_it_ran_on_held_sensor_values() {
    // Criterion: with the robot's frames lost for its 41st to 45th status frame (five periods),
    // the controller's longest run of cycles on held sensor values is 4 to 7 cycles long and
    // starts within 5 cycles of the robot's cycle 40 (the two clocks' phase), none of them late
    // by the controller's own doing; under `continue` all 100 cycles run.
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let (c, r) = outage(false, OnDriveFault::Continue, OnSensorLoss::Continue, 1.0, Lost::Robot, FIVE);
    let (c, _) = (c.unwrap(), r.unwrap());
    let h = c.summary.held_sensor_cycles.clone().expect("real time: the held cycles are counted");
    assert!((4..=7).contains(&h.longest), "{h:?}");
    assert!(h.longest_from_cycle.abs_diff(40) <= 5, "{h:?}");
    assert!(h.total >= h.longest && h.late == 0 && h.stopped_by.is_none(), "{h:?}");
    assert_eq!(c.summary.cycles, 100);
}

#[test]
fn by_default_the_controller_stops_when_the_robots_frames_stop_for_two_periods() {
    // Criterion: under the defaults (--on-sensor-loss stop, --sensor-timeout 2) the same outage
    // ends the controller's run at its second cycle on held values, before the FMU steps on
    // it: within 5 + 2 cycles of the robot's cycle 40, with a message naming the cycles; the
    // log's last row is that cycle's outputs. Before this, the controller ran on to the end.
    for canopen in [false, true] {
        let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
        let (c, r) = outage(canopen, OnDriveFault::default(), OnSensorLoss::default(), 1.0, Lost::Robot, FIVE);
        let (c, _) = (c.unwrap(), r.unwrap());
        let h = c.summary.held_sensor_cycles.clone().expect("real time: the held cycles are counted");
        let message = h.stopped_by.as_deref().expect("the run stopped on the lost robot");
        assert!(message.starts_with("the robot's sensor frames did not come for 2 periods (cycles "), "{message}");
        assert!(message.contains("--on-sensor-loss"), "{message}");
        assert_eq!((h.longest, h.late), (2, 0), "canopen {canopen}: {h:?}");
        let stopped = h.longest_from_cycle + 1;
        assert_eq!(c.summary.cycles, stopped, "canopen {canopen}: no step on the second held cycle");
        assert!(stopped.abs_diff(41) <= 6, "canopen {canopen}: stopped at {stopped}");
        assert_eq!(c.log.rows as u64, stopped + 1, "canopen {canopen}: rows 0..=k");
        assert!(c.summary.drive_faults.as_ref().is_none_or(|f| f.stopped_by.is_none()), "{:?}", c.summary);
    }
}

#[test]
fn a_controller_started_before_its_robot_waits_for_the_robots_frames() {
    // Criterion (written before the run): a controller started 0.5 s before its robot starts
    // its clock only once the robot's frames have come (the summary's start wait at least
    // 0.45 s), so its first step runs on the robot's values: every input of its log's first
    // row holds a value (with CANopen the angles are the positions read by SDO at the
    // start-up), the held-value count stays 0, all 100 cycles run, and the robot's drives
    // never fault. Before, the controller stepped on its inputs' start values until the
    // robot came (2 s of that commanded -10 A on a thigh and lifted the body 13 mm when the
    // drives were enabled). DBC: the controller's ticks fall half a period after the robot's
    // frames, so the robot's latency from its set to the commands computed from it is about
    // half a period (measured mean 5.3 ms of 10); the criterion is below 0.8 of a period.
    for canopen in [false, true] {
        let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
        let (c, r) = pair(canopen, 1.0, 1.2, std::time::Duration::from_millis(500));
        assert!(c.summary.start_wait_s >= 0.45, "canopen {canopen}: {}", c.summary.start_wait_s);
        assert_eq!(c.summary.cycles, 100, "canopen {canopen}");
        let held = c.summary.held_sensor_cycles.as_ref().unwrap();
        assert_eq!(held.total, 0, "canopen {canopen}: {held:?}");
        let inputs: Vec<&str> =
            c.log.cols.keys().filter(|n| n.ends_with(".angle") || n.starts_with("body.")).map(|n| n.as_str()).collect();
        assert!(inputs.len() >= 24, "{inputs:?}");
        for n in inputs {
            assert!(c.log.col(n)[0].is_finite(), "canopen {canopen}: {n} has no value in the first row");
        }
        assert_eq!(r.summary.first_watchdog_fault_cycle, None, "canopen {canopen}");
        if !canopen {
            let rt = r.summary.timing.as_ref().unwrap();
            assert!(rt.latency_mean_s < 0.8 * 0.01, "{rt:?}");
        }
    }
}

#[test]
fn a_controller_whose_robot_never_comes_fails_after_its_timeout_naming_the_frames() {
    // Criterion: with no robot, the real-time controller ends after --timeout (0.5 s here)
    // with an error naming the robot and the missing messages, and runs no cycle.
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let db = Database::hexapod();
    let dir = tempfile::tempdir().unwrap();
    let hub = InProcessHub::new();
    let pace = Pace { timeout: std::time::Duration::from_millis(500), ..Pace::new(Mode::Realtime, 1.0) };
    let began = std::time::Instant::now();
    let e = run_paced(&db, "controller", mapping::CONTROLLER_MAPPING, hub.endpoint("controller"), pace, dir.path())
        .err()
        .expect("no robot: an error");
    assert!(began.elapsed().as_secs_f64() < 5.0, "{:?}", began.elapsed());
    assert!(e.starts_with("real-time start: no whole set of frames from Robot within 0.5 s; missing "), "{e}");
    assert!(e.contains("Posture") && e.contains("--timeout"), "{e}");
}

#[test]
fn after_a_stall_the_catch_up_sends_at_most_one_set_per_period() {
    // Criterion (written before the run): a controller stalled 0.3 s (30 periods) inside the
    // send of its 41st heartbeat steps every missed cycle (all 100 run) but does not send them
    // back to back: within the first period of wall time after it resumes at most 4 heartbeats
    // go out (the stalled cycle's, the catch-up's first and its last, and the first cycle on
    // time again, whose tick falls in that period; first written as 3, which forgot that one:
    // measured 0.00, 0.44, 1.27 and 9.85 ms after the resume; before, one per missed cycle,
    // about 30), and at least 20 catch-up cycles are counted as not sent.
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let db = Database::hexapod();
    let dir = tempfile::tempdir().unwrap();
    let hub = InProcessHub::new();
    let heartbeat = db.messages.iter().find(|m| m.name == "Heartbeat").unwrap().id;
    let sent = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let stall = std::time::Duration::from_millis(300);
    let c_bus =
        common::Stall { inner: hub.endpoint("controller"), trigger: heartbeat, at: 41, stall, sent: sent.clone() };
    let r_bus = hub.endpoint("robot");
    let pace = |duration| Pace {
        on_drive_fault: OnDriveFault::Reset,
        sensor_loss: SensorLoss { policy: OnSensorLoss::Continue, ..SensorLoss::default() },
        ..Pace::new(Mode::Realtime, duration)
    };
    let (c, _r) = std::thread::scope(|s| {
        let r = s.spawn(|| run_paced(&db, "robot", mapping::ROBOT_MAPPING, r_bus, pace(1.1), dir.path()));
        let c = s.spawn(|| run_paced(&db, "controller", mapping::CONTROLLER_MAPPING, c_bus, pace(1.0), dir.path()));
        (c.join().unwrap().unwrap(), r.join().unwrap().unwrap())
    });
    assert_eq!(c.summary.cycles, 100);
    let sent = sent.lock().unwrap();
    let resumed = sent[40];
    let burst = sent.iter().filter(|&&t| t >= resumed && t < resumed + std::time::Duration::from_millis(10)).count();
    let rel: Vec<f64> = sent[38..].iter().map(|&t| (t.duration_since(sent[38])).as_secs_f64() * 1e3).collect();
    assert!(burst <= 4, "{burst} heartbeats in the period after the stall: {rel:.2?}");
    let t = c.summary.timing.as_ref().unwrap();
    assert!(t.sets_not_sent >= 20, "{t:?}");
    assert_eq!(sent.len() as u64, 100 - t.sets_not_sent + 1, "one heartbeat per sent cycle and the last set");
}

#[test]
fn with_end_with_controller_the_robot_ends_when_its_controllers_run_ends() {
    // Criterion (written before the run): a robot run for 3 s with --end-with-controller beside
    // a controller run for 1 s ends cleanly (no error, `ended_with_peer`) at the cycle its
    // controller's last set came (DBC: the heartbeat's run_ends; CANopen: every drive NMT
    // stopped), which is after the controller's 100 cycles and long before the robot's 300
    // (within 10 cycles of the 100: the two clocks start within a few periods); its drives
    // never fault.
    for canopen in [false, true] {
        let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
        let robot = Pace { end_with_peer: true, ..Pace::new(Mode::Realtime, 3.0) };
        let (c, r) = pair_paced(canopen, Pace::new(Mode::Realtime, 1.0), robot, std::time::Duration::ZERO);
        assert_eq!(c.summary.cycles, 100, "canopen {canopen}");
        let ended = r.summary.controller_ended_at.expect("the controller's end was seen");
        assert!(r.summary.ended_with_peer && r.summary.cycles == ended, "canopen {canopen}: {:?}", r.summary);
        assert!((100..110).contains(&ended), "canopen {canopen}: ended at robot cycle {ended}");
        assert_eq!(r.summary.first_watchdog_fault_cycle, None, "canopen {canopen}");
        assert_eq!(r.log.rows as u64, ended + 1, "canopen {canopen}: every cycle run and the outputs at its end");
    }
}
