//! Shared by the integration tests: the real FMUs (build/fmu/, made by `cargo xtask fmus`; `make
//! test` builds them first) run as the two hexapod roles, and the CSV logs read back.
#![allow(dead_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Duration;

use can_bridge::bus::{Bus, InProcessBus};
use can_bridge::busload::Bitrates;
use can_bridge::dbc::Database;
use can_bridge::drive_fault::OnDriveFault;
use can_bridge::launch::prepare;
use can_bridge::mapping::{self, Mapping};
use can_bridge::node::{Node, RunConfig};
use can_bridge::pacing::Mode;
use can_bridge::sensor_loss::SensorLoss;
use can_bridge::stats::Summary;

pub fn fmu(name: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../build/fmu").join(name);
    assert!(p.is_file(), "{} is missing: build the FMUs first with `cargo xtask fmus` (make test does)", p.display());
    p
}

pub const RATES: Bitrates = Bitrates { nominal: 1e6, data: 5e6 };

/// 6-DoF walking on even terrain (Case B of Sec. 5.1).
pub fn sets(role: &str) -> Vec<String> {
    match role {
        "controller" => vec!["control.mode=3".into(), "posture.Kt=1.0".into(), "gait.cycles=4".into()],
        _ => vec!["terrain.bump.enabled=false".into()],
    }
}

pub struct Run {
    pub summary: Summary,
    pub log: Table,
}

pub fn run_node(
    db: &Database,
    role: &str,
    bus: InProcessBus,
    mode: Mode,
    duration: f64,
    dir: &Path,
) -> Result<Run, String> {
    let text = match role {
        "controller" => mapping::CONTROLLER_MAPPING,
        _ => mapping::ROBOT_MAPPING,
    };
    run_node_with(db, role, text, bus, mode, duration, dir)
}

/// [`run_node`] with the mapping `text` (e.g. the CANopen ones).
pub fn run_node_with(
    db: &Database,
    role: &str,
    text: &str,
    bus: InProcessBus,
    mode: Mode,
    duration: f64,
    dir: &Path,
) -> Result<Run, String> {
    run_paced(db, role, text, bus, Pace::new(mode, duration), dir)
}

/// How long a lockstep node waits for a cycle's set before the peer counts as lost.
pub const TIMEOUT: Duration = Duration::from_secs(20);

/// How a test node runs.
pub struct Pace {
    pub mode: Mode,
    pub duration: f64,
    pub timeout: Duration,
    /// The controller's answer to a drive's fault.
    pub on_drive_fault: OnDriveFault,
    /// The controller's answer to a robot whose frames stop (real time).
    pub sensor_loss: SensorLoss,
    /// The robot ends with its controller (`--end-with-controller`).
    pub end_with_peer: bool,
}

impl Pace {
    /// The bridge's defaults (its CLI's) in `mode` for `duration` s.
    pub fn new(mode: Mode, duration: f64) -> Pace {
        Pace {
            mode,
            duration,
            timeout: TIMEOUT,
            on_drive_fault: OnDriveFault::Stop,
            sensor_loss: SensorLoss::default(),
            end_with_peer: false,
        }
    }
}

/// [`run_node_with`] with its own pacing.
pub fn run_paced(
    db: &Database,
    role: &str,
    text: &str,
    bus: impl Bus + 'static,
    pace: Pace,
    dir: &Path,
) -> Result<Run, String> {
    let file = if role == "controller" { "HexapodController.fmu" } else { "HexapodPlant.fmu" };
    let m = Mapping::parse(text, role)?;
    let p = prepare(db, &m, &fmu(file), role, &sets(role), None, Some(pace.duration), RATES, false)?;
    let log = dir.join(format!("{role}.csv"));
    let cfg = RunConfig {
        mode: pace.mode,
        period: p.period,
        duration: p.duration,
        timeout: pace.timeout,
        log: Some(log.clone()),
        record: vec![],
        stop: None,
        on_drive_fault: pace.on_drive_fault,
        sensor_loss: pace.sensor_loss,
        start: None,
        end_with_peer: pace.end_with_peer,
    };
    let summary = Node::new(db, p.resolved, p.fmu, Box::new(bus), cfg, m.driver)?.run()?;
    Ok(Run { summary, log: Table::read(&log) })
}

/// A CSV log: column name -> values (an empty cell is NaN).
pub struct Table {
    pub cols: HashMap<String, Vec<f64>>,
    pub rows: usize,
}

impl Table {
    pub fn read(p: &Path) -> Table {
        let text = std::fs::read_to_string(p).unwrap();
        let mut lines = text.lines();
        let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
        let mut cols: HashMap<String, Vec<f64>> = names.iter().map(|n| (n.clone(), Vec::new())).collect();
        let mut rows = 0;
        for l in lines {
            for (n, v) in names.iter().zip(l.split(',')) {
                cols.get_mut(n).unwrap().push(if v.is_empty() { f64::NAN } else { v.parse().unwrap() });
            }
            rows += 1;
        }
        Table { cols, rows }
    }

    pub fn col(&self, n: &str) -> &[f64] {
        self.cols.get(n).unwrap_or_else(|| panic!("no column {n}"))
    }
}

/// The pair's exchange, every cycle of `cycles`: the robot's currents are the controller's through
/// `current(leg, joint, x)`, the controller's angles the robot's through `angle(leg, joint, x)`,
/// its body sensors the robot's through `sensor(name, x)`; bit for bit.
pub fn assert_exchanged(
    c: &Run,
    r: &Run,
    cycles: usize,
    current: impl Fn(usize, &str, f64) -> f64,
    angle: impl Fn(usize, &str, f64) -> f64,
    sensor: impl Fn(&str, f64) -> f64,
) {
    for k in 0..cycles {
        for i in 1..=6 {
            for j in ["rotating", "thigh", "shank"] {
                let name = format!("leg[{i}].{j}.current");
                assert_eq!(r.log.col(&name)[k], current(i, j, c.log.col(&name)[k]), "{name} row {k}");
                let name = format!("leg[{i}].{j}.angle");
                assert_eq!(c.log.col(&name)[k], angle(i, j, r.log.col(&name)[k]), "{name} row {k}");
            }
        }
        for s in ["pitch", "roll", "height", "x", "y", "yaw"] {
            let name = format!("body.{s}");
            assert_eq!(c.log.col(&name)[k], sensor(s, r.log.col(&name)[k]), "{name} row {k}");
        }
    }
}

/// A xorshift generator with a fixed seed: a test's random frames are the same in every run
/// (and a failure reproducible).
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// A number in 0..n.
    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }

    /// An index into a collection of `n` elements.
    pub fn index(&mut self, n: usize) -> usize {
        self.below(n as u64) as usize
    }
}

/// Fault injection: a bus that loses everything its node sends while the number of `trigger`
/// frames (by identifier) sent so far lies in `lost` (e.g. the controller's 40th to 44th SYNC:
/// five periods without a command reaching the robot).
pub struct Outage<B: Bus> {
    pub inner: B,
    pub trigger: u32,
    pub lost: std::ops::Range<u64>,
    sent: u64,
}

impl<B: Bus> Outage<B> {
    pub fn new(inner: B, trigger: u32, lost: std::ops::Range<u64>) -> Outage<B> {
        Outage { inner, trigger, lost, sent: 0 }
    }
}

impl<B: Bus> Bus for Outage<B> {
    fn send(&mut self, frame: &can_bridge::bus::Frame) -> std::io::Result<()> {
        if frame.id == self.trigger {
            self.sent += 1;
        }
        if self.lost.contains(&self.sent) { Ok(()) } else { self.inner.send(frame) }
    }

    fn recv(&mut self, timeout: Option<Duration>) -> std::io::Result<Option<can_bridge::bus::Received>> {
        self.inner.recv(timeout)
    }

    fn name(&self) -> &str {
        self.inner.name()
    }
}

/// Fault injection: a bus whose node stalls for `stall` inside its send of the `at`-th `trigger`
/// frame (as a host that stops the process), and which records when each `trigger` frame
/// went out.
pub struct Stall<B: Bus> {
    pub inner: B,
    pub trigger: u32,
    pub at: u64,
    pub stall: Duration,
    pub sent: std::sync::Arc<std::sync::Mutex<Vec<std::time::Instant>>>,
}

impl<B: Bus> Bus for Stall<B> {
    fn send(&mut self, frame: &can_bridge::bus::Frame) -> std::io::Result<()> {
        if frame.id == self.trigger {
            let mut sent = self.sent.lock().unwrap();
            if sent.len() as u64 + 1 == self.at {
                std::thread::sleep(self.stall);
            }
            sent.push(std::time::Instant::now());
        }
        self.inner.send(frame)
    }

    fn recv(&mut self, timeout: Option<Duration>) -> std::io::Result<Option<can_bridge::bus::Received>> {
        self.inner.recv(timeout)
    }

    fn name(&self) -> &str {
        self.inner.name()
    }
}
