//! The CANopen side of a bridge node with `--drives canopen`: the frames the DBC does not
//! describe. The [`crate::transport::Transport`] hands every frame whose COB-ID the port
//! [claims](Port::claims) to it, and sends what it answers.
//!
//! - [`Drives`] (robot): the drives of the mapping, one [`DriveNode`] each. A SYNC ends a period:
//!   every drive takes its RPDO, applies its current and sends its TPDOs. In lockstep only the
//!   SYNC of the node's cycle k counts (its counter (k mod 240) + 1 when the drives check
//!   counters, 0x1019 = 240); the set of a cycle is complete with it.
//! - [`Master`] (controller): at start-up NMT reset communication until every drive has booted,
//!   by SDO the SYNC counter (0x1019 = 240), the mode (0x6060 = cyclic synchronous torque), the
//!   mappings of RPDO1 and TPDO1 as the cycles encode and decode them (CiA 301's procedure,
//!   [`super::pdo`]; a drive whose mapping is fixed must already have them), and the enable
//!   sequence through the controlword (shutdown, switch on, enable operation, each confirmed by
//!   the statusword), then NMT start. Each cycle: the RPDOs (controlword enable
//!   operation, target torque = the FMU's current) and then the SYNC; the TPDO1s that come after
//!   that SYNC are the cycle's (lockstep: the set is complete when every drive's has come). A
//!   drive whose statusword shows a fault is answered by `--on-drive-fault`
//!   ([`crate::drive_fault`]); with `reset` its controlword walks it back to operation enabled,
//!   one transition per cycle as its statusword confirms each: fault reset (a rising edge of
//!   bit 7), shutdown, switch on and enable operation.
//!
//! Values (the FMU's side) are in the order of the mapping's drives: the robot's outputs are
//! each drive's angle then its rate (when mapped), its inputs the drives' currents; the
//! controller's outputs are the currents, its inputs the angles.

use std::time::{Duration, Instant};

use super::cia402::{self, State};
use super::drive::{CoFrame, DriveNode, DriveReport, HEARTBEAT_COB, NMT_COB, SDO_RX_COB, SDO_TX_COB, SYNC_COB};
use super::od::{
    AMPS_PER_MILLE, HEARTBEAT_TIME_S, MODE_CST, RAD_PER_INC, RPDO1, TPDO1, TPDO2_EVERY, dictionary, mapping_value,
};
use super::sdo::{Response, download_request, parse_response, upload_request};
use crate::bus::{Bus, Frame};
use crate::dbc::MessageDef;
use crate::drive_fault::{FaultWatch, OnDriveFault};
use crate::mapping::{DriverConfig, Resolved};
use crate::protocol::RoleKind;
use crate::stats::CanOpenStats;

/// The SYNC counter's overflow value the master configures (CiA 301: 2..=240).
pub const SYNC_OVERFLOW: u8 = 240;

/// The SYNC counter of cycle k.
pub fn sync_counter(k: u64) -> u8 {
    (k % u64::from(SYNC_OVERFLOW)) as u8 + 1
}

/// What the drives need from the mapping.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveSetup {
    pub node_ids: Vec<u8>,
    /// Each drive's rate is an output of the FMU too (0x606C velocity actual).
    pub rates: bool,
    pub kt: f64,
    pub current_limit: f64,
    pub watchdog_periods: u32,
}

fn frame((id, data): CoFrame) -> Frame {
    Frame { id, extended: false, fd: false, data }
}

/// The aggregate of the drives' reports (the DBC protocol's driver status).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DrivesStatus {
    pub fault: bool,
    pub disabled: bool,
    pub limited: bool,
    pub missed_periods: u32,
    /// Every drive is NMT stopped (the master's last frames stop them).
    pub stopped: bool,
}

impl DrivesStatus {
    fn of(reports: impl Iterator<Item = DriveReport>) -> DrivesStatus {
        let all = DrivesStatus { stopped: true, ..DrivesStatus::default() };
        reports.fold(all, |a, r| DrivesStatus {
            fault: a.fault || r.fault,
            disabled: a.disabled || !r.enabled,
            limited: a.limited || r.limited,
            missed_periods: a.missed_periods.max(r.missed_periods),
            stopped: a.stopped && r.stopped,
        })
    }
}

/// The robot's drives.
pub struct Drives {
    nodes: Vec<DriveNode>,
    rates: bool,
    /// Lockstep: the cycle whose SYNC is awaited; `None`: real time (every SYNC counts).
    cycle: Option<u64>,
    /// A SYNC of the awaited cycle (lockstep), or any SYNC since the last take (real time).
    synced: bool,
    /// Per drive its next heartbeat, and the earliest of them (the frame loop's quick test).
    next_heartbeat: Vec<Instant>,
    earliest_heartbeat: Instant,
    stats: CanOpenStats,
}

impl Drives {
    pub fn new(setup: &DriveSetup) -> Drives {
        let od = dictionary(setup.kt, setup.current_limit);
        let mut d = Drives {
            nodes: setup.node_ids.iter().map(|&id| DriveNode::new(&od, id, setup.watchdog_periods)).collect(),
            rates: setup.rates,
            cycle: None,
            synced: false,
            next_heartbeat: Vec::new(),
            earliest_heartbeat: Instant::now(),
            stats: CanOpenStats::default(),
        };
        d.schedule_heartbeats();
        d
    }

    /// Every drive's next heartbeat one producer time from now.
    fn schedule_heartbeats(&mut self) {
        let now = Instant::now();
        self.next_heartbeat = self.nodes.iter().map(|n| now + Duration::from_secs_f64(n.heartbeat_period())).collect();
        self.earliest_heartbeat = self.next_heartbeat.iter().copied().min().unwrap_or(now);
    }

    /// Power-on: every drive's boot-up message.
    fn boot(&mut self, out: &mut Vec<Frame>) {
        self.schedule_heartbeats();
        for n in &mut self.nodes {
            out.push(frame(n.boot()));
        }
    }

    /// The heartbeats that are due (called for every received frame: nothing to do until the
    /// earliest is due).
    fn heartbeats(&mut self, out: &mut Vec<Frame>) {
        let now = Instant::now();
        if now < self.earliest_heartbeat {
            return;
        }
        // a drive without a heartbeat (0x1017 = 0) is looked at again in a second
        let mut earliest = now + Duration::from_secs(1);
        for (n, due) in self.nodes.iter().zip(self.next_heartbeat.iter_mut()) {
            let period = n.heartbeat_period();
            if period > 0.0 && now >= *due {
                out.push(frame(n.heartbeat()));
                *due = now + Duration::from_secs_f64(period);
            }
            if period > 0.0 {
                earliest = earliest.min(*due);
            }
        }
        self.earliest_heartbeat = earliest;
    }

    fn claims(&self, cob: u32) -> bool {
        cob == NMT_COB
            || cob == SYNC_COB
            || self.nodes.iter().any(|n| cob == SDO_RX_COB + u32::from(n.id) || cob == rpdo_cob(n))
    }

    fn intake(&mut self, f: &Frame, out: &mut Vec<Frame>) {
        if f.id == SYNC_COB {
            self.on_sync(&f.data, out);
            return;
        }
        for (n, due) in self.nodes.iter_mut().zip(self.next_heartbeat.iter_mut()) {
            let before = n.heartbeat_period();
            let answers = n.on_frame(f.id, &f.data);
            self.stats.emergencies += answers.iter().filter(|(id, _)| is_emcy(*id)).count() as u64;
            out.extend(answers.into_iter().map(frame));
            if n.heartbeat_period() != before {
                // a new producer heartbeat time starts now
                *due = Instant::now();
                self.earliest_heartbeat = *due;
            }
        }
        if f.id == NMT_COB {
            self.stats.nmt_commands += 1;
        } else if (SDO_RX_COB + 1..=SDO_RX_COB + 127).contains(&f.id) {
            self.stats.sdo_requests += 1;
        } else {
            self.stats.rpdos += 1;
        }
    }

    fn on_sync(&mut self, data: &[u8], out: &mut Vec<Frame>) {
        // lockstep: the SYNC of cycle k only (by its counter, when it carries one); a node
        // that is already synced for k takes no second one
        if let Some(k) = self.cycle {
            let expected = data.first().is_none_or(|&c| c == sync_counter(k));
            if self.synced || !expected {
                self.stats.stale_syncs += 1;
                return;
            }
        }
        self.stats.syncs += 1;
        self.synced = true;
        for n in &mut self.nodes {
            let frames = n.sync(data);
            self.stats.emergencies += frames.iter().filter(|(id, _)| is_emcy(*id)).count() as u64;
            out.extend(frames.into_iter().map(frame));
        }
    }

    /// The plant's outputs: per drive its angle, then its rate when mapped.
    fn put_outputs(&mut self, values: &[f64]) {
        let per = if self.rates { 2 } else { 1 };
        for (n, v) in self.nodes.iter_mut().zip(values.chunks(per)) {
            n.set_actual(v[0], if self.rates { v[1] } else { 0.0 });
        }
    }

    /// The currents of this period (after the SYNC; without one, the watchdog counts it unless
    /// this side began the period `late`, catching up after its own stall: the master was not
    /// silent, its SYNCs came in the period that drained them).
    fn take(&mut self, late: bool, out: &mut Vec<Frame>) -> (Vec<Option<f64>>, DrivesStatus) {
        if !self.synced && !late {
            self.stats.missed_syncs += 1;
            for n in &mut self.nodes {
                let frames = n.missed_sync();
                self.stats.emergencies += frames.iter().filter(|(id, _)| is_emcy(*id)).count() as u64;
                out.extend(frames.into_iter().map(frame));
            }
        }
        self.synced = false;
        let currents = self.nodes.iter().map(|n| Some(n.current())).collect();
        (currents, DrivesStatus::of(self.nodes.iter().map(DriveNode::report)))
    }
}

/// The RPDO1 COB-ID a drive listens on (its 0x1400 sub 1; none when bit 31 says not valid).
fn rpdo_cob(n: &DriveNode) -> u32 {
    let v = n.sdo.get_u32(0x1400, 1);
    if v & 0x8000_0000 != 0 { u32::MAX } else { v & 0x7FF }
}

fn is_emcy(cob: u32) -> bool {
    (0x081..=0x0FF).contains(&cob)
}

/// The controller as the drives' master.
pub struct Master {
    ids: Vec<u8>,
    /// Per drive: the target torque (per mille) of the next RPDO.
    targets: Vec<i16>,
    /// Per drive: TPDO1 of this cycle came.
    tpdo1: Vec<bool>,
    /// Per drive: the newest position actual (rad), statusword and NMT state by heartbeat.
    angles: Vec<Option<f64>>,
    statuswords: Vec<u16>,
    /// Per drive: the error code of its last EMCY (0: none, or "error reset").
    emcy_codes: Vec<u16>,
    /// Per drive: the controlword of its last RPDO (the fault reset's edge needs the one before).
    controlwords: Vec<u16>,
    /// The run has ended: the next RPDOs shut every drive down (CiA 402 transition 8) with a
    /// target of 0, so that it goes to ready to switch on, at zero current, instead of faulting
    /// at its watchdog.
    ending: bool,
    faults: FaultWatch,
    stats: CanOpenStats,
}

impl Master {
    pub fn new(setup: &DriveSetup, on_fault: OnDriveFault) -> Master {
        let n = setup.node_ids.len();
        Master {
            ids: setup.node_ids.clone(),
            targets: vec![0; n],
            tpdo1: vec![false; n],
            angles: vec![None; n],
            statuswords: vec![0; n],
            emcy_codes: vec![0; n],
            controlwords: vec![cia402::CW_ENABLE_OPERATION; n],
            ending: false,
            faults: FaultWatch::new(on_fault, setup.node_ids.iter().map(|id| format!("drive {id}")).collect()),
            stats: CanOpenStats::default(),
        }
    }

    fn index_of(&self, cob: u32, base: u32) -> Option<usize> {
        cob.checked_sub(base).and_then(|id| self.ids.iter().position(|&n| u32::from(n) == id))
    }

    fn claims(&self, cob: u32) -> bool {
        [0x180, 0x280, HEARTBEAT_COB, 0x080, SDO_TX_COB].iter().any(|&b| self.index_of(cob, b).is_some())
    }

    fn intake(&mut self, f: &Frame) {
        let d = &f.data;
        if let Some(i) = self.index_of(f.id, 0x180) {
            if d.len() == 8 {
                self.statuswords[i] = u16::from_le_bytes([d[0], d[1]]);
                self.angles[i] = Some(f64::from(i32::from_le_bytes([d[2], d[3], d[4], d[5]])) * RAD_PER_INC);
                self.tpdo1[i] = true;
                if State::of_statusword(self.statuswords[i]) == Some(State::Fault) {
                    self.stats.fault_statuswords += 1;
                }
            } else {
                self.stats.bad_pdo_length += 1;
            }
        } else if self.index_of(f.id, 0x280).is_some() {
            if d.len() != 6 {
                self.stats.bad_pdo_length += 1;
            }
        } else if let Some(i) = self.index_of(f.id, 0x080) {
            self.stats.emergencies += 1;
            if d.len() >= 2 {
                let code = u16::from_le_bytes([d[0], d[1]]);
                self.emcy_codes[i] = code;
                if code != 0 {
                    eprintln!("can-bridge: EMCY from node {}: error code {code:#06x}", f.id - 0x080);
                }
            }
        }
        // heartbeats and late SDO answers: nothing to do in the cycles
    }

    /// Start-up: every drive booted, configured and enabled, then NMT start. Every frame that
    /// is not an answer is dropped here (the robot repeats its DBC frames while it waits).
    pub fn start(&mut self, bus: &mut dyn Bus, timeout: Duration) -> Result<(), String> {
        let deadline = Instant::now() + timeout;
        let send = |bus: &mut dyn Bus, id: u32, data: Vec<u8>| {
            bus.send(&Frame { id, extended: false, fd: false, data }).map_err(|e| e.to_string())
        };
        // 1. reset communication (all nodes) until every drive has sent its boot-up message
        let mut booted = vec![false; self.ids.len()];
        while !booted.iter().all(|&b| b) {
            send(bus, NMT_COB, vec![0x82, 0])?;
            self.stats.nmt_commands += 1;
            let round = Instant::now() + Duration::from_millis(500);
            while Instant::now() < round.min(deadline) && !booted.iter().all(|&b| b) {
                if let Some(r) = bus.recv(Some(Duration::from_millis(50))).map_err(|e| e.to_string())?
                    && let Some(i) = self.index_of(r.frame.id, HEARTBEAT_COB)
                    && r.frame.data == [0]
                {
                    booted[i] = true;
                }
            }
            if Instant::now() >= deadline {
                let missing: Vec<String> =
                    self.ids.iter().zip(&booted).filter(|(_, b)| !**b).map(|(id, _)| id.to_string()).collect();
                return Err(format!(
                    "CANopen start-up: no boot-up message from drive(s) {} within {:.1} s (is the robot running with \
                     --drives canopen on {}?)",
                    missing.join(", "),
                    timeout.as_secs_f64(),
                    bus.name()
                ));
            }
        }
        // 2. configure and enable each drive by SDO
        for i in 0..self.ids.len() {
            let id = self.ids[i];
            // the answer, an abort among them
            let mut transfer = |index: u16, sub: u8, req: [u8; 8]| -> Result<Response, String> {
                send(bus, SDO_RX_COB + u32::from(id), req.to_vec())?;
                self.stats.sdo_requests += 1;
                loop {
                    let left = deadline.saturating_duration_since(Instant::now());
                    if left.is_zero() {
                        return Err(format!(
                            "CANopen start-up: drive {id} did not answer the SDO request on {index:#06x}"
                        ));
                    }
                    if let Some(r) = bus.recv(Some(left)).map_err(|e| e.to_string())?
                        && r.frame.id == SDO_TX_COB + u32::from(id)
                        && let Some(resp) = parse_response(&r.frame.data, index, sub)
                    {
                        return Ok(resp);
                    }
                }
            };
            let aborted = |index: u16, sub: u8, code: u32| {
                format!("CANopen start-up: drive {id} aborted the SDO transfer of {index:#06x}/{sub} with {code:#010x}")
            };
            let fixed = |mapping: u16, found: String, wanted: &[u32]| {
                format!(
                    "CANopen start-up: drive {id} does not let its PDO mapping {mapping:#06x} be changed, and it maps \
                     {found}, not the master's {wanted:08X?}"
                )
            };
            // the answer, the start-up's error on an abort
            macro_rules! sdo {
                ($index:expr, $sub:expr, $req:expr) => {{
                    let (index, sub) = ($index, $sub);
                    match transfer(index, sub, $req)? {
                        Response::Aborted(code) => return Err(aborted(index, sub, code)),
                        r => r,
                    }
                }};
            }
            sdo!(0x1019, 0, download_request(0x1019, 0, &[SYNC_OVERFLOW]));
            sdo!(0x6060, 0, download_request(0x6060, 0, &[MODE_CST as u8]));
            // the PDOs the cycles use, mapped as the master encodes and decodes them (CiA 301's
            // procedure; a drive whose mapping is fixed must already have it)
            for (comm, mapping, base, objects) in
                [(0x1400, 0x1600, 0x200, &RPDO1[..]), (0x1800, 0x1A00, 0x180, &TPDO1[..])]
            {
                let cob = base + u32::from(id);
                let entries: Vec<u32> = objects.iter().map(|&(i, s, t)| mapping_value(i, s, t.bits())).collect();
                let (invalid, valid) = ((cob | 0x8000_0000).to_le_bytes(), cob.to_le_bytes());
                // a drive whose mapping is fixed refuses the first or the second write
                let mapped = match transfer(comm, 1, download_request(comm, 1, &invalid))? {
                    Response::Written => match transfer(mapping, 0, download_request(mapping, 0, &[0]))? {
                        Response::Written => true,
                        _ => {
                            sdo!(comm, 1, download_request(comm, 1, &valid));
                            false
                        }
                    },
                    _ => false,
                };
                if mapped {
                    for (k, e) in (1..).zip(&entries) {
                        sdo!(mapping, k, download_request(mapping, k, &e.to_le_bytes()));
                    }
                    sdo!(mapping, 0, download_request(mapping, 0, &[entries.len() as u8]));
                    sdo!(comm, 1, download_request(comm, 1, &valid));
                } else {
                    let mut found = Vec::new();
                    for sub in 0..=8u8 {
                        let Response::Value(v) = sdo!(mapping, sub, upload_request(mapping, sub)) else {
                            return Err(format!("CANopen start-up: drive {id}: no value of {mapping:#06x}/{sub}"));
                        };
                        match sub {
                            0 if v as usize == entries.len() => {}
                            0 => return Err(fixed(mapping, format!("{v} objects"), &entries)),
                            _ => found.push(v),
                        }
                        if found.len() == entries.len() {
                            break;
                        }
                    }
                    if found != entries {
                        return Err(fixed(mapping, format!("{found:08X?}"), &entries));
                    }
                }
                // synchronous with every SYNC (type 1), as the cycles need
                match sdo!(comm, 2, upload_request(comm, 2)) {
                    Response::Value(1) => {}
                    _ => {
                        sdo!(comm, 2, download_request(comm, 2, &[1]));
                    }
                }
            }
            for (cw, state) in [
                (cia402::CW_SHUTDOWN, State::ReadyToSwitchOn),
                (cia402::CW_SWITCH_ON, State::SwitchedOn),
                (cia402::CW_ENABLE_OPERATION, State::OperationEnabled),
            ] {
                sdo!(0x6040, 0, download_request(0x6040, 0, &cw.to_le_bytes()));
                let Response::Value(sw) = sdo!(0x6041, 0, upload_request(0x6041, 0)) else {
                    return Err(format!("CANopen start-up: drive {id}: no statusword"));
                };
                if State::of_statusword(sw as u16) != Some(state) {
                    return Err(format!(
                        "CANopen start-up: drive {id}: controlword {cw:#06x} gave statusword {sw:#06x}, not {state:?}"
                    ));
                }
            }
            // the position now: in real time the first cycle's step comes before any TPDO1
            // (they answer the SYNC sent after it), so it runs on these
            let Response::Value(p) = sdo!(0x6064, 0, upload_request(0x6064, 0)) else {
                return Err(format!("CANopen start-up: drive {id}: no position actual value (0x6064)"));
            };
            self.angles[i] = Some(f64::from(p as i32) * RAD_PER_INC);
        }
        // 3. operational: the PDOs run
        send(bus, NMT_COB, vec![0x01, 0])?;
        self.stats.nmt_commands += 1;
        Ok(())
    }

    /// The FMU's currents (A) for the next RPDOs.
    fn put_outputs(&mut self, currents: &[f64]) -> Result<(), String> {
        for (t, &c) in self.targets.iter_mut().zip(currents) {
            if !c.is_finite() {
                return Err(format!("target current {c} is not finite (an FMU output)"));
            }
            let x = c / AMPS_PER_MILLE;
            *t = (x.signum() * (x.abs() + 0.5).floor()).clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16;
        }
        Ok(())
    }

    /// The controlword of drive `i`'s next RPDO: enable operation, or (`--on-drive-fault reset`,
    /// after a fault) the command that leads from the state its statusword shows towards
    /// operation enabled (CiA 402 transitions 15, 2, 3 + 4).
    fn controlword(&mut self, k: u64, i: usize) -> u16 {
        if self.ending {
            return cia402::CW_SHUTDOWN;
        }
        if !self.faults.recovering(i) {
            return cia402::CW_ENABLE_OPERATION;
        }
        match State::of_statusword(self.statuswords[i]) {
            Some(State::Fault) if self.controlwords[i] & cia402::CW_FAULT_RESET == 0 => {
                self.faults.acknowledge(k, i);
                cia402::CW_FAULT_RESET
            }
            // bit 7 back to 0 first: the next reset is a rising edge again
            Some(State::Fault) => cia402::CW_DISABLE_VOLTAGE,
            Some(State::SwitchOnDisabled) => cia402::CW_SHUTDOWN,
            _ => cia402::CW_ENABLE_OPERATION,
        }
    }

    /// Cycle k's frames: every drive's RPDO1, then the SYNC; at the end (the last set) an NMT
    /// stop of all nodes after them: the PDO exchange is over.
    fn frames(&mut self, k: u64, out: &mut Vec<Frame>) {
        for i in 0..self.ids.len() {
            let (id, t) = (self.ids[i], if self.ending { 0 } else { self.targets[i] });
            let cw = self.controlword(k, i);
            self.controlwords[i] = cw;
            let (cw, t) = (cw.to_le_bytes(), t.to_le_bytes());
            out.push(Frame {
                id: 0x200 + u32::from(id),
                extended: false,
                fd: false,
                data: vec![cw[0], cw[1], t[0], t[1]],
            });
        }
        out.push(Frame { id: SYNC_COB, extended: false, fd: false, data: vec![sync_counter(k)] });
        if self.ending {
            out.push(Frame { id: NMT_COB, extended: false, fd: false, data: vec![0x02, 0] });
        }
    }

    /// Every drive's TPDO1 of the cycle has come (TPDO2, every tenth SYNC, feeds no input).
    fn complete(&self) -> bool {
        self.tpdo1.iter().all(|&b| b)
    }

    fn missing(&self) -> Vec<String> {
        self.ids.iter().zip(&self.tpdo1).filter(|(_, b)| !**b).map(|(id, _)| format!("TPDO1 of drive {id}")).collect()
    }

    /// The angles of cycle `k`: lockstep, only a complete set is used. Each statusword that
    /// came is a report to the fault watch, as of cycle `k` (in real time the TPDO1s answer the
    /// last SYNC, which a catch-up may have sent a few cycles before): in fault, or (while a
    /// reset is under way) not yet back in operation enabled.
    fn take(&mut self, k: u64, lockstep: bool) -> Vec<Option<f64>> {
        for i in (0..self.ids.len()).filter(|&i| self.tpdo1[i]) {
            let (sw, code) = (self.statuswords[i], self.emcy_codes[i]);
            let state = State::of_statusword(sw);
            let faulted =
                state == Some(State::Fault) || (self.faults.recovering(i) && state != Some(State::OperationEnabled));
            self.faults.report(k, i, faulted, || match code {
                0 => format!("statusword {sw:#06x}"),
                c => format!("statusword {sw:#06x}, EMCY {c:#06x}"),
            });
        }
        let complete = self.complete();
        self.tpdo1.fill(false);
        if lockstep && !complete { vec![None; self.ids.len()] } else { self.angles.clone() }
    }
}

/// A CANopen frame of the drives' protocol in words (`can-bridge decode --drives canopen`), with
/// its fields as JSON; `None` for an identifier that is not one of the predefined connection set.
pub fn describe(cob: u32, d: &[u8]) -> Option<(String, serde_json::Value)> {
    let u16_at = |i: usize| d.get(i..i + 2).map(|b| u16::from_le_bytes([b[0], b[1]]));
    let i32_at = |i: usize| d.get(i..i + 4).map(|b| i32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    let node = cob & 0x7F;
    let (kind, fields) = match cob & !0x7F {
        _ if cob == NMT_COB => ("NMT", serde_json::json!({"command": d.first(), "node": d.get(1)})),
        _ if cob == SYNC_COB => ("SYNC", serde_json::json!({"counter": d.first()})),
        0x080 => ("EMCY", serde_json::json!({"node": node, "code": u16_at(0), "register": d.get(2)})),
        0x180 => (
            "TPDO1",
            serde_json::json!({
                "node": node, "statusword": u16_at(0),
                "state": u16_at(0).and_then(State::of_statusword).map(|s| format!("{s:?}")),
                "position_rad": i32_at(2).map(|p| f64::from(p) * RAD_PER_INC),
                "torque_per_mille": u16_at(6).map(|t| t as i16),
            }),
        ),
        0x200 => (
            "RPDO1",
            serde_json::json!({
                "node": node, "controlword": u16_at(0),
                "target_current_a": u16_at(2).map(|t| f64::from(t as i16) * AMPS_PER_MILLE),
            }),
        ),
        0x280 => (
            "TPDO2",
            serde_json::json!({
                "node": node, "velocity_rad_s": i32_at(0).map(|v| f64::from(v) * RAD_PER_INC),
                "current_a": u16_at(4).map(|c| f64::from(c as i16) * AMPS_PER_MILLE),
            }),
        ),
        0x580 | 0x600 => (
            if cob & !0x7F == 0x580 { "SDO response" } else { "SDO request" },
            serde_json::json!({"node": node, "command": d.first(), "index": u16_at(1), "sub": d.get(3)}),
        ),
        0x700 => ("Heartbeat", serde_json::json!({"node": node, "state": d.first()})),
        _ => return None,
    };
    let words = match fields.as_object() {
        Some(o) => o.iter().filter(|(_, v)| !v.is_null()).map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>(),
        None => Vec::new(),
    };
    Some((format!("{kind} {}", words.join(" ")), serde_json::json!({"canopen": kind, "fields": fields})))
}

/// The scaling of a drive object the mapping links to an FMU variable: (factor, min, max,
/// unit) of its physical value (`mapping --json`, and through it the master's bus quantisation).
pub fn object_scaling(index: u16) -> (f64, f64, f64, &'static str) {
    match index {
        0x6071 => (AMPS_PER_MILLE, f64::from(i16::MIN) * AMPS_PER_MILLE, f64::from(i16::MAX) * AMPS_PER_MILLE, "A"),
        0x6064 => (RAD_PER_INC, f64::from(i32::MIN) * RAD_PER_INC, f64::from(i32::MAX) * RAD_PER_INC, "rad"),
        0x606C => (RAD_PER_INC, f64::from(i32::MIN) * RAD_PER_INC, f64::from(i32::MAX) * RAD_PER_INC, "rad/s"),
        _ => (1.0, f64::NEG_INFINITY, f64::INFINITY, ""),
    }
}

/// The CANopen frames of one control period for the bus-load budget: the SYNC, each drive's
/// RPDO1 and TPDO1, and its TPDO2 and heartbeat at their share (every tenth SYNC; 0x1017's
/// 100 ms). EMCY and SDO are not periodic and left out.
pub fn period_frames(node_ids: &[u8], period: f64) -> Vec<(MessageDef, f64)> {
    let def = |name: String, id: u32, len: usize, transmitter: &str, every: f64| {
        let m = MessageDef {
            name,
            id,
            extended: false,
            fd: false,
            len,
            transmitter: transmitter.to_owned(),
            signals: Vec::new(),
            counter: 0,
            crc: 0,
            cycle_time: Some(every),
            comment: None,
        };
        (m, (period / every).min(1.0))
    };
    let mut out = vec![def("SYNC".into(), SYNC_COB, 1, "Controller", period)];
    let tpdo2 = period * f64::from(TPDO2_EVERY);
    for &n in node_ids {
        let id = u32::from(n);
        out.push(def(format!("RPDO1_{n}"), 0x200 + id, 4, "Controller", period));
        out.push(def(format!("TPDO1_{n}"), 0x180 + id, 8, "Robot", period));
        out.push(def(format!("TPDO2_{n}"), 0x280 + id, 6, "Robot", tpdo2));
        out.push(def(format!("Heartbeat_{n}"), HEARTBEAT_COB + id, 1, "Robot", HEARTBEAT_TIME_S.max(period)));
    }
    out
}

/// The CANopen side of a node.
pub enum Port {
    Drives(Drives),
    /// Boxed: the master carries its drives' fault watch besides their values.
    Master(Box<Master>),
}

impl Port {
    /// The port a resolved mapping asks for (none without `[drives]`): the robot's drives, with
    /// the driver settings' limit and watchdog, or the controller's master.
    pub fn new(res: &Resolved, driver: Option<DriverConfig>, on_fault: OnDriveFault) -> Option<Port> {
        let d = res.drives.as_ref()?;
        let setup = DriveSetup {
            node_ids: d.links.iter().map(|l| l.node_id).collect(),
            rates: d.links.iter().any(|l| l.rate.is_some()),
            kt: d.kt,
            current_limit: driver.map_or(super::od::RATED_CURRENT_A, |c| c.current_limit),
            watchdog_periods: driver.map_or(2, |c| c.watchdog_periods),
        };
        Some(match res.role {
            RoleKind::Robot => Port::Drives(Drives::new(&setup)),
            _ => Port::Master(Box::new(Master::new(&setup, on_fault))),
        })
    }

    /// Is a frame with this (standard) identifier the port's?
    pub fn claims(&self, cob: u32) -> bool {
        match self {
            Port::Drives(d) => d.claims(cob),
            Port::Master(m) => m.claims(cob),
        }
    }

    /// Before the first cycle: the drives boot; the master starts them.
    pub fn start(&mut self, bus: &mut dyn Bus, timeout: Duration) -> Result<(), String> {
        match self {
            Port::Drives(d) => {
                let mut out = Vec::new();
                d.boot(&mut out);
                out.iter().try_for_each(|f| bus.send(f)).map_err(|e| e.to_string())
            }
            Port::Master(m) => m.start(bus, timeout),
        }
    }

    /// Take in a claimed frame; what the port answers goes into `out`.
    pub fn intake(&mut self, f: &Frame, out: &mut Vec<Frame>) {
        match self {
            Port::Drives(d) => d.intake(f, out),
            Port::Master(m) => m.intake(f),
        }
    }

    /// Frames due by the wall clock (the drives' heartbeats).
    pub fn poll(&mut self, out: &mut Vec<Frame>) {
        if let Port::Drives(d) = self {
            d.heartbeats(out);
        }
    }

    /// Lockstep: from now on the frames of cycle k.
    pub fn set_cycle(&mut self, k: u64) {
        match self {
            Port::Drives(d) => {
                d.cycle = Some(k);
            }
            Port::Master(m) => m.tpdo1.fill(false),
        }
    }

    /// The FMU's outputs of the port (see the module's doc for the order).
    pub fn put_outputs(&mut self, values: &[f64]) -> Result<(), String> {
        match self {
            Port::Drives(d) => {
                d.put_outputs(values);
                Ok(())
            }
            Port::Master(m) => m.put_outputs(values),
        }
    }

    /// The run has ended: the master's next (last) RPDOs shut the drives down.
    pub fn farewell(&mut self) {
        if let Port::Master(m) = self {
            m.ending = true;
        }
    }

    /// The frames the node sends in cycle k (the master's RPDOs and SYNC).
    pub fn frames(&mut self, k: u64, out: &mut Vec<Frame>) {
        if let Port::Master(m) = self {
            m.frames(k, out);
        }
    }

    /// Has the other side been heard at all (the drives: a SYNC; the master hears its drives
    /// at its start-up)?
    pub fn heard(&self) -> bool {
        match self {
            Port::Drives(d) => d.stats.syncs > 0,
            Port::Master(_) => true,
        }
    }

    /// Lockstep: has everything of the cycle come?
    pub fn complete(&self) -> bool {
        match self {
            Port::Drives(d) => d.synced,
            Port::Master(m) => m.complete(),
        }
    }

    pub fn missing(&self) -> Vec<String> {
        match self {
            Port::Drives(d) if !d.synced => vec!["SYNC".into()],
            Port::Drives(_) => Vec::new(),
            Port::Master(m) => m.missing(),
        }
    }

    /// The FMU's inputs from the port this cycle, and (robot) the drives' status.
    pub fn take(
        &mut self,
        k: u64,
        lockstep: bool,
        late: bool,
        out: &mut Vec<Frame>,
    ) -> (Vec<Option<f64>>, Option<DrivesStatus>) {
        match self {
            Port::Drives(d) => {
                let (v, s) = d.take(late, out);
                (v, Some(s))
            }
            Port::Master(m) => (m.take(k, lockstep), None),
        }
    }

    /// The master: why the run is to end now (a drive's fault under `--on-drive-fault stop`).
    pub fn fault_stop(&self) -> Option<&str> {
        match self {
            Port::Master(m) => m.faults.stop(),
            Port::Drives(_) => None,
        }
    }

    /// The master: the drives' faults and what was done about them.
    pub fn fault_stats(&self) -> Option<&crate::drive_fault::FaultStats> {
        match self {
            Port::Master(m) => Some(m.faults.stats()),
            Port::Drives(_) => None,
        }
    }

    pub fn stats(&self) -> &CanOpenStats {
        match self {
            Port::Drives(d) => &d.stats,
            Port::Master(m) => &m.stats,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> DriveSetup {
        DriveSetup { node_ids: vec![1, 2], rates: true, kt: 1.0, current_limit: 10.0, watchdog_periods: 2 }
    }

    fn f(id: u32, data: &[u8]) -> Frame {
        Frame { id, extended: false, fd: false, data: data.to_vec() }
    }

    #[test]
    fn the_sync_counter_runs_from_1_to_240() {
        assert_eq!((sync_counter(0), sync_counter(239), sync_counter(240), sync_counter(241)), (1, 240, 1, 2));
    }

    #[test]
    fn lockstep_drives_take_only_their_cycle_s_sync() {
        let mut d = Drives::new(&setup());
        let mut out = Vec::new();
        d.cycle = Some(5);
        d.intake(&f(SYNC_COB, &[sync_counter(4)]), &mut out);
        assert!(!d.synced && d.stats.stale_syncs == 1, "another cycle's SYNC");
        d.intake(&f(SYNC_COB, &[sync_counter(5)]), &mut out);
        d.intake(&f(SYNC_COB, &[sync_counter(5)]), &mut out);
        assert!(d.synced && d.stats.syncs == 1 && d.stats.stale_syncs == 2, "a second SYNC in a cycle");
        let (currents, status) = d.take(false, &mut out);
        assert_eq!(currents, [Some(0.0), Some(0.0)]);
        assert!(status.disabled && !status.fault);
        // a period without its SYNC is counted
        d.take(false, &mut out);
        assert_eq!(d.stats.missed_syncs, 1);
    }

    #[test]
    fn the_master_rounds_currents_to_the_object_and_refuses_non_finite_ones() {
        let mut m = Master::new(&setup(), OnDriveFault::Stop);
        m.put_outputs(&[1.234_9, -0.005]).unwrap();
        assert_eq!(m.targets, [123, -1], "10 mA, half away from zero");
        m.put_outputs(&[400.0, -400.0]).unwrap();
        assert_eq!(m.targets, [i16::MAX, i16::MIN], "saturated to the object");
        assert!(m.put_outputs(&[f64::NAN, 0.0]).unwrap_err().contains("not finite"));
        let mut out = Vec::new();
        m.put_outputs(&[1.0, 2.0]).unwrap();
        m.frames(241, &mut out);
        assert_eq!(
            out.iter().map(|f| (f.id, f.data.clone())).collect::<Vec<_>>(),
            [(0x201, vec![0x0F, 0, 100, 0]), (0x202, vec![0x0F, 0, 200, 0]), (SYNC_COB, vec![2]),]
        );
    }

    /// Drive `i`'s TPDO1 with statusword `state`, as the master takes it (the cycle's set).
    fn tpdo1(m: &mut Master, i: usize, state: State) {
        let sw = state.statusword().to_le_bytes();
        m.intake(&f(0x181 + i as u32, &[sw[0], sw[1], 0, 0, 0, 0, 0, 0]));
    }

    /// The controlwords of cycle k's RPDOs.
    fn controlwords(m: &mut Master, k: u64) -> Vec<u16> {
        let mut out = Vec::new();
        m.frames(k, &mut out);
        out.iter().filter(|f| f.id != SYNC_COB).map(|f| u16::from_le_bytes([f.data[0], f.data[1]])).collect()
    }

    #[test]
    fn with_reset_the_master_walks_a_faulted_drive_back_to_operation_enabled() {
        use cia402::{CW_DISABLE_VOLTAGE, CW_ENABLE_OPERATION, CW_FAULT_RESET, CW_SHUTDOWN};
        let mut m = Master::new(&setup(), OnDriveFault::Reset);
        assert_eq!(controlwords(&mut m, 0), [CW_ENABLE_OPERATION; 2]);
        // drive 2 faults with an EMCY; drive 1 runs on
        m.intake(&f(0x082, &[0x50, 0x82, 0x11, 0, 0, 0, 0, 0]));
        tpdo1(&mut m, 0, State::OperationEnabled);
        tpdo1(&mut m, 1, State::Fault);
        m.take(0, true);
        assert_eq!(controlwords(&mut m, 1), [CW_ENABLE_OPERATION, CW_FAULT_RESET]);
        // the reset's answer is late: bit 7 goes back to 0, so that the next reset is an edge
        tpdo1(&mut m, 1, State::Fault);
        m.take(0, false);
        assert_eq!(controlwords(&mut m, 2)[1], CW_DISABLE_VOLTAGE);
        m.take(0, false);
        assert_eq!(controlwords(&mut m, 3)[1], CW_FAULT_RESET);
        for (state, cw) in [(State::SwitchOnDisabled, CW_SHUTDOWN), (State::ReadyToSwitchOn, CW_ENABLE_OPERATION)] {
            tpdo1(&mut m, 1, state);
            m.take(0, false);
            assert!(m.faults.recovering(1), "{state:?} is not running yet");
            assert_eq!(controlwords(&mut m, 4)[1], cw, "from {state:?}");
        }
        tpdo1(&mut m, 1, State::OperationEnabled);
        m.take(0, false);
        let s = m.faults.stats();
        assert_eq!((s.faults, s.acknowledged, s.recovered, s.first_fault_cycle), (1, 1, 1, Some(0)));
        assert_eq!(controlwords(&mut m, 5), [CW_ENABLE_OPERATION; 2]);
    }

    #[test]
    fn without_reset_the_master_keeps_commanding_enable_operation() {
        for policy in [OnDriveFault::Stop, OnDriveFault::Continue] {
            let mut m = Master::new(&setup(), policy);
            tpdo1(&mut m, 0, State::Fault);
            m.take(0, true);
            assert_eq!(controlwords(&mut m, 1), [cia402::CW_ENABLE_OPERATION; 2], "{policy:?}");
            let stop = m.faults.stop();
            assert_eq!(stop.is_some(), policy == OnDriveFault::Stop, "{policy:?}: {stop:?}");
            if let Some(message) = stop {
                assert!(message.starts_with("fault of drive 1 at cycle 0 (statusword 0x0008)"), "{message}");
            }
        }
    }

    /// The master's start-up against two drives of dictionary `objects`, answered on an
    /// in-process bus by a thread.
    fn start_against(objects: Vec<super::super::od::Object>) -> Result<(), String> {
        use crate::bus::InProcessHub;
        let hub = InProcessHub::new();
        let (mut master_bus, mut drives_bus) = (hub.endpoint("master"), hub.endpoint("drives"));
        let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let responder = {
            let done = done.clone();
            std::thread::spawn(move || {
                let mut nodes: Vec<DriveNode> = [1, 2].map(|id| DriveNode::new(&objects, id, 2)).into();
                while !done.load(std::sync::atomic::Ordering::Relaxed) {
                    let Ok(Some(r)) = drives_bus.recv(Some(Duration::from_millis(10))) else { continue };
                    for n in &mut nodes {
                        for answer in n.on_frame(r.frame.id, &r.frame.data) {
                            drives_bus.send(&frame(answer)).unwrap();
                        }
                    }
                }
            })
        };
        let result = Master::new(&setup(), OnDriveFault::Stop).start(&mut master_bus, Duration::from_secs(5));
        done.store(true, std::sync::atomic::Ordering::Relaxed);
        responder.join().unwrap();
        result
    }

    #[test]
    fn the_master_maps_its_pdos_and_accepts_a_fixed_mapping_only_when_it_is_its_own() {
        use super::super::od::{DataType, with_fixed_mappings};
        assert_eq!(start_against(dictionary(1.0, 10.0)), Ok(()), "dynamic mapping");
        assert_eq!(start_against(with_fixed_mappings(dictionary(1.0, 10.0), &TPDO1)), Ok(()), "fixed, the same");
        let other =
            [(0x6041, 0, DataType::Unsigned16), (0x6064, 0, DataType::Integer32), (0x6078, 0, DataType::Integer16)];
        let e = start_against(with_fixed_mappings(dictionary(1.0, 10.0), &other)).unwrap_err();
        assert!(
            e.contains(
                "drive 1 does not let its PDO mapping 0x1a00 be changed, and it maps [60410010, 60640020, 60780010]"
            ),
            "{e}"
        );
    }

    #[test]
    fn frames_are_described_by_their_cob_ids() {
        let (text, v) = describe(0x185, &[0x37, 0x02, 0x39, 0x30, 0, 0, 0xFA, 0]).unwrap();
        assert!(text.starts_with("TPDO1 "), "{text}");
        assert_eq!(v["fields"]["state"], "OperationEnabled");
        assert_eq!(v["fields"]["torque_per_mille"], 250);
        assert!((v["fields"]["position_rad"].as_f64().unwrap() - 0.12345).abs() < 1e-12);
        assert_eq!(describe(0x080, &[7]).unwrap().1["fields"]["counter"], 7);
        assert_eq!(describe(0x085, &[0x50, 0x82, 0x11]).unwrap().1["fields"]["code"], 0x8250);
        assert!(describe(0x3A0, &[0; 8]).is_none(), "a CO_ sensor frame is the DBC's");
    }
}
