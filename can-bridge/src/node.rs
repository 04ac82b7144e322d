//! The gateway: one FMU on the bus as one DBC node, cycle by cycle.
//!
//! Cycle k (t_k = k * period, the same arithmetic as the co-simulation master):
//!
//! - **lockstep**: send this node's messages (FMU outputs at t_k, role signals), wait until one
//!   valid frame of every message the other nodes send has arrived for cycle k, set the inputs,
//!   `fmi2DoStep(t_k, t_{k+1} - t_k)`. Both nodes doing this is exactly a Jacobi co-simulation
//!   whose exchanged values pass through the DBC's quantisation. Counters must advance by exactly
//!   1, so nothing replayed or out of order is taken.
//! - **realtime**: wake at each tick of the wall clock, take the newest valid frame of each
//!   message (holding older values; the robot side waits up to half a period for a command set
//!   that is late because the two clocks are out of phase), step, send the outputs. Deadline misses, the wake-up jitter
//!   and, on the robot side, the end-to-end latency (sensor frames sent -> the commands computed
//!   from them received) are measured.
//!
//! Lockstep start-up: while waiting in cycles 0 and 1, a node repeats its frames of cycles 0..=k
//! every 50 ms, so the two may be started in any order (the first frames of the node that is
//! ready first may go out before the other listens).
//!
//! Every received frame goes through the length, checksum and counter checks first; rejected
//! frames and frames of unknown identifiers are counted, never used.

use std::collections::{HashMap, VecDeque};
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::bus::{Bus, Frame, Received};
use crate::codec::{self, Reject};
use crate::dbc::Database;
use crate::driver::{DriverStatus, Drivers};
use crate::e2e;
use crate::fmu::Fmu;
use crate::mapping::{DriverConfig, Resolved, RoleKind, Variable};

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    Lockstep,
    Realtime,
}

/// Run settings.
#[derive(Debug, Clone)]
pub struct RunConfig {
    pub mode: Mode,
    /// Control period, s.
    pub period: f64,
    /// Simulated time, s (a whole number of periods).
    pub duration: f64,
    /// Lockstep: longest wait for a cycle's frames before the peer counts as lost.
    pub timeout: Duration,
    /// Realtime: the largest counter step accepted (frames lost in between are counted).
    pub max_counter_step: u8,
    pub log: Option<PathBuf>,
    /// FMU outputs to log besides the mapped ones (`*` = all outputs).
    pub record: Vec<String>,
    /// Set (by a signal handler) to end the run early and cleanly: the log is flushed and the
    /// summary says at which cycle.
    pub stop: Option<&'static AtomicBool>,
}

/// Reception counts of one message.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct MessageStats {
    pub accepted: u64,
    /// Frames missing between accepted ones (counter jumps; realtime only).
    pub lost: u64,
    pub wrong_length: u64,
    pub bad_checksum: u64,
    pub repeated_counter: u64,
    pub stale_counter: u64,
}

impl MessageStats {
    fn count(&mut self, r: Reject) {
        match r {
            Reject::WrongLength => self.wrong_length += 1,
            Reject::BadChecksum => self.bad_checksum += 1,
            Reject::RepeatedCounter => self.repeated_counter += 1,
            Reject::StaleCounter => self.stale_counter += 1,
        }
    }

    pub fn rejected(&self) -> u64 {
        self.wrong_length + self.bad_checksum + self.repeated_counter + self.stale_counter
    }
}

/// Timing figures (realtime mode), in seconds.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Timing {
    pub deadline_misses: u64,
    pub jitter_mean_s: f64,
    pub jitter_p99_s: f64,
    pub jitter_max_s: f64,
    pub latency_samples: u64,
    pub latency_mean_s: f64,
    pub latency_p99_s: f64,
    pub latency_max_s: f64,
}

/// What a run did.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Summary {
    pub node: String,
    pub mode: String,
    pub cycles: u64,
    pub period_s: f64,
    pub wall_time_s: f64,
    pub messages: std::collections::BTreeMap<String, MessageStats>,
    pub rejected_total: u64,
    /// Frames with an identifier outside this node's receive set.
    pub unknown_id: u64,
    /// Lockstep: cycles whose set did not arrive within the timeout (robot side).
    pub peer_timeouts: u64,
    /// Lockstep: times the start-up frames (cycles 0 and 1) were repeated while waiting.
    pub startup_repeats: u64,
    /// Robot: heartbeat cycle numbers that were not the robot's own cycle.
    pub cycle_mismatches: u64,
    pub timing: Option<Timing>,
    /// Robot: periods with the watchdog fault set, the first such cycle, periods limited.
    pub watchdog_fault_periods: u64,
    pub first_watchdog_fault_cycle: Option<u64>,
    pub current_limited_periods: u64,
    /// Controller: status frames from the drivers that reported a watchdog fault.
    pub drivers_reported_fault: u64,
    /// The run was ended early by a signal (SIGINT/SIGTERM) after `cycles` cycles.
    pub stopped_early: bool,
}

/// One message of the receive set: its counter check, the accepted frames not used yet, the
/// newest values used, and its counts.
pub struct RxSlot {
    pub msg: usize,
    guard: e2e::Receiver,
    pub queue: VecDeque<(Vec<f64>, Instant)>,
    pub latest: Option<Vec<f64>>,
    pub stats: MessageStats,
}

/// The receive side of a node: every frame goes through [`Inbox::intake`], which files the
/// valid ones of the receive set and counts everything else. Never panics, whatever arrives.
pub struct Inbox<'a> {
    db: &'a Database,
    pub slots: Vec<RxSlot>,
    slot_of: HashMap<(u32, bool), usize>,
    /// Frames whose identifier is not in the receive set.
    pub unknown_id: u64,
}

impl<'a> Inbox<'a> {
    /// `lockstep`: counters must step by exactly 1 from the sender's first frame; otherwise any
    /// first counter, then steps up to `max_counter_step`.
    pub fn new(db: &'a Database, messages: &[usize], lockstep: bool, max_counter_step: u8) -> Inbox<'a> {
        let slots: Vec<RxSlot> = messages
            .iter()
            .map(|&m| RxSlot {
                msg: m,
                guard: if lockstep { e2e::Receiver::expecting_first(1) } else { e2e::Receiver::new(max_counter_step) },
                queue: VecDeque::new(),
                latest: None,
                stats: MessageStats::default(),
            })
            .collect();
        let slot_of =
            slots.iter().enumerate().map(|(i, s)| ((db.messages[s.msg].id, db.messages[s.msg].extended), i)).collect();
        Inbox { db, slots, slot_of, unknown_id: 0 }
    }

    /// Check and file one received frame.
    pub fn intake(&mut self, r: Received) {
        let f = &r.frame;
        let Some(&i) = self.slot_of.get(&(f.id, f.extended)) else {
            self.unknown_id += 1;
            return;
        };
        let slot = &mut self.slots[i];
        let msg = &self.db.messages[slot.msg];
        let decoded = if f.fd != msg.fd { Err(Reject::WrongLength) } else { codec::decode_message(msg, &f.data) };
        match decoded.and_then(|d| slot.guard.check(d.counter).map(|lost| (d, lost))) {
            Ok((d, lost)) => {
                slot.stats.accepted += 1;
                slot.stats.lost += u64::from(lost);
                slot.queue.push_back((d.values, r.at));
            }
            Err(reason) => slot.stats.count(reason),
        }
    }
}

/// One bridge node.
pub struct Node<'a> {
    db: &'a Database,
    res: Resolved,
    fmu: Fmu,
    bus: Box<dyn Bus>,
    cfg: RunConfig,
    inbox: Inbox<'a>,
    /// For each rx link, its receive slot; for each tx link, its index in `tx_messages`.
    rx_slot: Vec<usize>,
    tx_index: Vec<usize>,
    tx_counters: Vec<u8>,
    tx_values: Vec<Vec<f64>>,
    out_vars: Vec<Variable>,
    in_vars: Vec<Variable>,
    record_vars: Vec<Variable>,
    drivers: Option<Drivers>,
    summary: Summary,
    /// Controller: robot_cycle of the last sensor set consumed.
    last_sensor_cycle: Option<u64>,
    /// Robot: send time of each sensor set by its cycle's low 16 bits.
    sensor_sent: HashMap<u16, Instant>,
    latencies: Vec<f64>,
    peer_lost: bool,
    /// The frames of the current and of the previous cycle (lockstep start-up repeats them).
    sent: Vec<Frame>,
    prev_sent: Vec<Frame>,
}

/// Lockstep start-up: how often the frames of cycles 0 and 1 are repeated while waiting.
const STARTUP_REPEAT: Duration = Duration::from_millis(50);
/// How often a waiting node looks at the stop flag.
const STOP_POLL: Duration = Duration::from_millis(100);

fn now_to(deadline: Instant) -> Duration {
    deadline.saturating_duration_since(Instant::now())
}

impl<'a> Node<'a> {
    pub fn new(
        db: &'a Database,
        res: Resolved,
        fmu: Fmu,
        bus: Box<dyn Bus>,
        cfg: RunConfig,
        driver: Option<DriverConfig>,
    ) -> Result<Node<'a>, String> {
        let inbox = Inbox::new(db, &res.rx_messages, cfg.mode == Mode::Lockstep, cfg.max_counter_step);
        // the receive slots are in rx_messages order, the tx values in tx_messages order
        let index_in =
            |list: &[usize], m: usize| list.iter().position(|&x| x == m).expect("a link's message is in its list");
        let rx_slot = res.rx.iter().map(|l| index_in(&res.rx_messages, l.message)).collect();
        let tx_index = res.tx.iter().map(|l| index_in(&res.tx_messages, l.message)).collect();
        let tx_values = res.tx_messages.iter().map(|&m| vec![0.0; db.messages[m].signals.len()]).collect();
        let out_vars = res.tx.iter().map(|l| l.variable.clone()).collect();
        let in_vars: Vec<Variable> = res.rx.iter().map(|l| l.variable.clone()).collect();
        let mut record_vars = Vec::new();
        for name in &cfg.record {
            if name == "*" {
                record_vars.extend(fmu.outputs());
            } else {
                record_vars.push(fmu.any_variable(name)?.0);
            }
        }
        let drivers = match (res.role, driver) {
            (RoleKind::Robot, Some(d)) => Some(Drivers::new(d, in_vars.len())),
            (RoleKind::Robot, None) => return Err("role robot needs driver settings".into()),
            _ => None,
        };
        let summary = Summary {
            node: res.node.clone(),
            mode: format!("{:?}", cfg.mode).to_lowercase(),
            period_s: cfg.period,
            ..Summary::default()
        };
        Ok(Node {
            db,
            tx_counters: vec![0; res.tx_messages.len()],
            res,
            fmu,
            bus,
            cfg,
            inbox,
            rx_slot,
            tx_index,
            tx_values,
            out_vars,
            in_vars,
            record_vars,
            drivers,
            summary,
            last_sensor_cycle: None,
            sensor_sent: HashMap::new(),
            latencies: Vec::new(),
            peer_lost: false,
            sent: Vec::new(),
            prev_sent: Vec::new(),
        })
    }

    /// Value of a role signal received this cycle (from the slot's current values).
    fn role_rx(&self, name: &str, current: &[Option<Vec<f64>>]) -> Option<f64> {
        let &(m, s) = self.res.role_rx.get(name)?;
        let i = self.inbox.slots.iter().position(|sl| sl.msg == m)?;
        current[i].as_ref().map(|v| v[s])
    }

    fn set_role_tx(&mut self, name: &str, value: f64) {
        if let Some(&(m, s)) = self.res.role_tx.get(name)
            && let Some(j) = self.res.tx_messages.iter().position(|&x| x == m)
        {
            self.tx_values[j][s] = value;
        }
    }

    /// Encode and send this node's messages for cycle k.
    fn send_all(&mut self, k: u64, outputs: &[f64], status: DriverStatus) -> Result<(), String> {
        for ((l, &j), &v) in self.res.tx.iter().zip(&self.tx_index).zip(outputs) {
            self.tx_values[j][l.signal] = v;
        }
        match self.res.role {
            RoleKind::Controller => {
                self.set_role_tx("cycle", (k & 0xFFFF_FFFF) as f64);
                // lockstep: the set of cycle k is complete by construction; realtime: enable the
                // drivers only once every sensor message has been received
                let ready = self.cfg.mode == Mode::Lockstep || self.inbox.slots.iter().all(|s| s.latest.is_some());
                self.set_role_tx("enable", f64::from(u8::from(ready)));
                self.set_role_tx("sensor_cycle", self.last_sensor_cycle.map_or(65535.0, |c| (c & 0xFFFF) as f64));
            }
            RoleKind::Robot => {
                self.set_role_tx("robot_cycle", (k & 0xFFFF_FFFF) as f64);
                self.set_role_tx("watchdog_fault", f64::from(u8::from(status.watchdog_fault)));
                self.set_role_tx("disabled", f64::from(u8::from(status.disabled)));
                self.set_role_tx("current_limited", f64::from(u8::from(status.current_limited)));
                self.set_role_tx("missed_periods", f64::from(status.missed_periods.min(255)));
            }
            RoleKind::Plain => {}
        }
        self.prev_sent = std::mem::take(&mut self.sent);
        for j in 0..self.res.tx_messages.len() {
            let msg = &self.db.messages[self.res.tx_messages[j]];
            let data = codec::encode_message(msg, &self.tx_values[j], self.tx_counters[j])
                .map_err(|e| format!("cycle {k}: {e} (is an FMU output not finite?)"))?;
            self.tx_counters[j] = (self.tx_counters[j] + 1) & 0x0F;
            let frame = Frame { id: msg.id, extended: msg.extended, fd: msg.fd, data };
            self.bus.send(&frame).map_err(|e| e.to_string())?;
            self.sent.push(frame);
        }
        if self.res.role == RoleKind::Robot {
            self.sensor_sent.insert((k & 0xFFFF) as u16, Instant::now());
            if self.sensor_sent.len() > 4096 {
                let keep = (k & 0xFFFF) as u16;
                self.sensor_sent.retain(|&c, _| keep.wrapping_sub(c) < 1024);
            }
        }
        Ok(())
    }

    /// Lockstep: wait until every receive slot holds a frame (or the time runs out).
    fn wait_for_set(&mut self, k: u64) -> Result<bool, String> {
        let limit = if self.peer_lost { Duration::from_secs_f64(self.cfg.period) } else { self.cfg.timeout };
        let deadline = Instant::now() + limit;
        let mut next_repeat = Instant::now() + STARTUP_REPEAT;
        while self.inbox.slots.iter().any(|s| s.queue.is_empty()) {
            if self.stopping() {
                return Ok(false);
            }
            // start-up: the other node may not have listened when our first frames went out.
            // While waiting in cycles 0 and 1, repeat the frames of cycles 0..=k every 50 ms
            // (same bytes, same counters: a receiver that has them already drops the copies as
            // repeated or stale). The other node's cycle-1 set shows it had our cycle 0; from
            // cycle 2 on nothing is repeated.
            let startup = k <= 1;
            if startup && Instant::now() >= next_repeat {
                let earlier: &[Frame] = if k == 1 { &self.prev_sent } else { &[] };
                for f in earlier.iter().chain(&self.sent) {
                    self.bus.send(f).map_err(|e| e.to_string())?;
                }
                self.summary.startup_repeats += 1;
                next_repeat = Instant::now() + STARTUP_REPEAT;
            }
            let wait = now_to(deadline).min(if startup { now_to(next_repeat) } else { STOP_POLL });
            match self.bus.recv(Some(wait)).map_err(|e| e.to_string())? {
                Some(r) => self.inbox.intake(r),
                None if Instant::now() < deadline => {}
                None => {
                    let missing: Vec<&str> = self
                        .inbox
                        .slots
                        .iter()
                        .filter(|s| s.queue.is_empty())
                        .map(|s| self.db.messages[s.msg].name.as_str())
                        .collect();
                    if self.res.role == RoleKind::Robot {
                        if !self.peer_lost {
                            eprintln!(
                                "can-bridge: cycle {k}: no complete command set within {:.3} s (missing {}): the drivers count a missed period",
                                limit.as_secs_f64(),
                                missing.join(", ")
                            );
                        }
                        self.peer_lost = true;
                        self.summary.peer_timeouts += 1;
                        return Ok(false);
                    }
                    return Err(format!(
                        "cycle {k}: no complete set of frames within {:.3} s; missing {} (is the other node running on {}?)",
                        limit.as_secs_f64(),
                        missing.join(", "),
                        self.bus.name()
                    ));
                }
            }
        }
        self.peer_lost = false;
        Ok(true)
    }

    fn stopping(&self) -> bool {
        self.cfg.stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }

    /// Realtime: take in everything that has arrived, without waiting.
    fn drain(&mut self) -> Result<(), String> {
        while let Some(r) = self.bus.recv(Some(Duration::ZERO)).map_err(|e| e.to_string())? {
            self.inbox.intake(r);
        }
        Ok(())
    }

    /// Lockstep: the frames of cycle k (`None` when a stop was asked while waiting).
    fn gather_lockstep(&mut self, k: u64) -> Result<Option<Gathered>, String> {
        let complete = self.wait_for_set(k)?;
        if self.stopping() {
            return Ok(None);
        }
        let current = self
            .inbox
            .slots
            .iter_mut()
            .map(|s| if complete { s.queue.pop_front().map(|(v, _)| v) } else { None })
            .collect();
        Ok(Some(Gathered { current, valid: complete, newest_arrival: None }))
    }

    /// Real time: the newest frame of each message at the tick. The robot side waits until
    /// `grace` for a command set that is late because the two nodes' clocks are not in phase.
    fn gather_realtime(&mut self, grace: Instant) -> Result<Gathered, String> {
        self.drain()?;
        if self.res.role == RoleKind::Robot {
            while self.inbox.slots.iter().any(|s| s.queue.is_empty()) && Instant::now() < grace {
                match self.bus.recv(Some(now_to(grace))).map_err(|e| e.to_string())? {
                    Some(r) => self.inbox.intake(r),
                    None => break,
                }
            }
        }
        let mut g = Gathered { current: Vec::with_capacity(self.inbox.slots.len()), valid: true, newest_arrival: None };
        for s in &mut self.inbox.slots {
            let newest = s.queue.drain(..).next_back();
            g.valid &= newest.is_some();
            if let Some((v, at)) = newest {
                s.latest = Some(v);
                g.newest_arrival = Some(g.newest_arrival.map_or(at, |a| a.max(at)));
            }
            g.current.push(s.latest.clone());
        }
        Ok(g)
    }

    /// Robot: the drivers turn this cycle's commands into the plant's currents (`inputs`).
    fn drive(&mut self, k: u64, g: &Gathered, inputs: &mut [f64]) -> Result<DriverStatus, String> {
        let lockstep = self.cfg.mode == Mode::Lockstep;
        if g.valid
            && lockstep
            && let Some(c) = self.role_rx("cycle", &g.current)
            && c as u64 != (k & 0xFFFF_FFFF)
        {
            self.summary.cycle_mismatches += 1;
        }
        if g.valid
            && !lockstep
            && let Some(sc) = self.role_rx("sensor_cycle", &g.current)
            && sc < 65535.0
            && let Some(sent) = self.sensor_sent.get(&(sc as u16))
        {
            // arrival of the newest command frames minus the send time of the sensor set they
            // were computed from
            let arrival = g.newest_arrival.unwrap_or_else(Instant::now);
            self.latencies.push(arrival.saturating_duration_since(*sent).as_secs_f64());
        }
        let enable = self.role_rx("enable", &g.current).is_some_and(|e| e != 0.0);
        let cmd: Vec<f64> = self
            .res
            .rx
            .iter()
            .zip(&self.rx_slot)
            .map(|(l, &i)| g.current[i].as_ref().map_or(0.0, |v| v[l.signal]))
            .collect();
        let drivers = self.drivers.as_mut().expect("robot has drivers");
        inputs.copy_from_slice(drivers.period(if g.valid { Some((&cmd, enable)) } else { None }));
        let status = drivers.status();
        if status.watchdog_fault {
            self.summary.watchdog_fault_periods += 1;
            self.summary.first_watchdog_fault_cycle.get_or_insert(k);
        }
        if status.current_limited {
            self.summary.current_limited_periods += 1;
        }
        self.fmu.set_values(&self.in_vars, inputs)?;
        Ok(status)
    }

    /// Controller and plain roles: the received values become the FMU's inputs; an input whose
    /// message has never arrived keeps its start value.
    fn feed(&mut self, g: &Gathered, inputs: &mut [f64]) -> Result<(), String> {
        if self.res.role == RoleKind::Controller {
            if let Some(rc) = self.role_rx("robot_cycle", &g.current) {
                self.last_sensor_cycle = Some(rc as u64);
            }
            if self.role_rx("watchdog_fault", &g.current).is_some_and(|f| f != 0.0) {
                self.summary.drivers_reported_fault += 1;
            }
        }
        let mut vars = Vec::new();
        let mut vals = Vec::new();
        for (j, (l, &i)) in self.res.rx.iter().zip(&self.rx_slot).enumerate() {
            if let Some(v) = &g.current[i] {
                inputs[j] = v[l.signal];
                vars.push(l.variable.clone());
                vals.push(v[l.signal]);
            }
        }
        self.fmu.set_values(&vars, &vals)
    }

    fn open_log(&self) -> Result<Option<std::io::BufWriter<std::fs::File>>, String> {
        let Some(p) = &self.cfg.log else { return Ok(None) };
        let f = std::fs::File::create(p).map_err(|e| format!("cannot write log {}: {e}", p.display()))?;
        let mut w = std::io::BufWriter::new(f);
        let mut cols = vec!["time".to_string()];
        cols.extend(self.in_vars.iter().map(|v| v.name.clone()));
        cols.extend(self.out_vars.iter().map(|v| v.name.clone()));
        cols.extend(self.record_vars.iter().map(|v| v.name.clone()));
        if self.drivers.is_some() {
            cols.extend(
                ["driver.watchdog_fault", "driver.disabled", "driver.current_limited", "driver.missed_periods"]
                    .map(String::from),
            );
        }
        writeln!(w, "{}", cols.join(",")).map_err(|e| e.to_string())?;
        Ok(Some(w))
    }

    /// Run the whole experiment.
    pub fn run(mut self) -> Result<Summary, String> {
        let h = self.cfg.period;
        let n = (self.cfg.duration / h).round();
        if !(n >= 1.0 && (n * h - self.cfg.duration).abs() <= 1e-9 * self.cfg.duration.max(1.0)) {
            return Err(format!("the duration {} s is not a whole number of periods of {h} s", self.cfg.duration));
        }
        self.fmu.setup_and_initialize(0.0, self.cfg.duration)?;
        let mut log = self.open_log()?;
        let wall0 = Instant::now();
        let mut jitter = Vec::new();
        let result = self.cycles(n as u64, wall0, &mut log, &mut jitter);
        if let Some(mut w) = log {
            w.flush().map_err(|e| e.to_string())?;
        }
        result?;
        self.fmu.terminate()?;
        self.summary.wall_time_s = wall0.elapsed().as_secs_f64();
        self.summary.unknown_id = self.inbox.unknown_id;
        for s in &self.inbox.slots {
            self.summary.rejected_total += s.stats.rejected();
            self.summary.messages.insert(self.db.messages[s.msg].name.clone(), s.stats.clone());
        }
        if self.cfg.mode == Mode::Realtime {
            let t = self.summary.timing.get_or_insert_with(Timing::default);
            (t.jitter_mean_s, t.jitter_p99_s, t.jitter_max_s) = stats(&mut jitter);
            t.latency_samples = self.latencies.len() as u64;
            (t.latency_mean_s, t.latency_p99_s, t.latency_max_s) = stats(&mut self.latencies);
        }
        Ok(self.summary)
    }

    /// Cycles 0..n (and the outputs at t_n), logging each.
    fn cycles(
        &mut self,
        n: u64,
        wall0: Instant,
        log: &mut Option<std::io::BufWriter<std::fs::File>>,
        jitter: &mut Vec<f64>,
    ) -> Result<(), String> {
        let h = self.cfg.period;
        let lockstep = self.cfg.mode == Mode::Lockstep;
        let mut outputs = vec![0.0; self.out_vars.len()];
        let mut recorded = vec![0.0; self.record_vars.len()];
        let mut inputs = vec![f64::NAN; self.in_vars.len()];
        let mut status = self.drivers.as_ref().map(Drivers::status).unwrap_or_default();
        let driver_status = |s: DriverStatus, has: bool| has.then_some(s);
        let has_drivers = self.drivers.is_some();
        for k in 0..=n {
            if self.stopping() {
                self.summary.stopped_early = true;
                break;
            }
            let t = k as f64 * h;
            if !lockstep {
                let tick = wall0 + Duration::from_secs_f64(t);
                sleep_until(tick);
                jitter.push(Instant::now().saturating_duration_since(tick).as_secs_f64());
            }
            self.fmu.get_values(&self.out_vars, &mut outputs)?;
            self.fmu.get_values(&self.record_vars, &mut recorded)?;
            if k == n {
                inputs.fill(f64::NAN);
                if let Some(w) = log.as_mut() {
                    write_row(w, t, &inputs, &outputs, &recorded, driver_status(status, has_drivers), true)?;
                }
                break;
            }
            let gathered = if lockstep {
                self.send_all(k, &outputs, status)?;
                match self.gather_lockstep(k)? {
                    Some(g) => g,
                    None => {
                        self.summary.stopped_early = true;
                        break;
                    }
                }
            } else {
                self.gather_realtime(wall0 + Duration::from_secs_f64(t + 0.5 * h))?
            };
            if self.res.role == RoleKind::Robot {
                status = self.drive(k, &gathered, &mut inputs)?;
            } else {
                self.feed(&gathered, &mut inputs)?;
            }
            if let Some(w) = log.as_mut() {
                write_row(
                    w,
                    t,
                    &inputs,
                    &outputs,
                    &recorded,
                    driver_status(status, has_drivers),
                    !lockstep || k % 100 == 0,
                )?;
            }
            let t_next = (k + 1) as f64 * h;
            self.fmu.do_step(t, t_next - t)?;
            self.summary.cycles = k + 1;
            if !lockstep {
                self.fmu.get_values(&self.out_vars, &mut outputs)?;
                self.send_all(k, &outputs, status)?;
                if Instant::now() > wall0 + Duration::from_secs_f64(t_next) {
                    self.summary.deadline_misses_add();
                }
            }
        }
        Ok(())
    }
}

/// The frames gathered for one cycle: each receive slot's values (`None`: nothing received
/// yet), whether the set is complete (lockstep) or every message fresh (real time), and the
/// newest arrival time (real time).
struct Gathered {
    current: Vec<Option<Vec<f64>>>,
    valid: bool,
    newest_arrival: Option<Instant>,
}

impl Summary {
    fn deadline_misses_add(&mut self) {
        self.timing.get_or_insert_with(Timing::default).deadline_misses += 1;
    }
}

/// Mean, 99th percentile and maximum.
fn stats(v: &mut [f64]) -> (f64, f64, f64) {
    if v.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    v.sort_by(f64::total_cmp);
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let p99 = v[((v.len() - 1) as f64 * 0.99).round() as usize];
    (mean, p99, v[v.len() - 1])
}

/// Sleep until `deadline`: the OS sleep to about 1 ms before, then a short spin.
fn sleep_until(deadline: Instant) {
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return;
        }
        if left > Duration::from_millis(1) {
            std::thread::sleep(left - Duration::from_millis(1));
        } else {
            std::thread::yield_now();
        }
    }
}

fn write_row(
    w: &mut impl Write,
    t: f64,
    inputs: &[f64],
    outputs: &[f64],
    recorded: &[f64],
    status: Option<DriverStatus>,
    flush: bool,
) -> Result<(), String> {
    let mut line = String::with_capacity(32 * (1 + inputs.len() + outputs.len() + recorded.len()));
    let mut put = |x: f64| {
        if !line.is_empty() {
            line.push(',');
        }
        if x.is_finite() {
            // shortest text that reads back to the same f64
            line.push_str(&format!("{x:?}"));
        }
    };
    put(t);
    inputs.iter().chain(outputs).chain(recorded).for_each(|&x| put(x));
    if let Some(s) = status {
        for x in [
            s.watchdog_fault as u8 as f64,
            s.disabled as u8 as f64,
            s.current_limited as u8 as f64,
            f64::from(s.missed_periods),
        ] {
            put(x);
        }
    }
    writeln!(w, "{line}").map_err(|e| format!("writing the log: {e}"))?;
    if flush {
        w.flush().map_err(|e| format!("writing the log: {e}"))?;
    }
    Ok(())
}
