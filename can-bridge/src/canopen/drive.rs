//! One drive on the bus: NMT slave, heartbeat producer, SDO server, the SYNC-driven PDOs, the
//! CiA 402 state machine, EMCY and the watchdog. Frames in, frames out: the bus is the caller's.
//!
//! The period of a drive is the SYNC interval (the control period):
//! - RPDO1 (by default controlword, target torque) is synchronous (transmission type 1): what
//!   arrives is taken at the next SYNC, its objects written, the controlword (when mapped)
//!   processed and the target applied there;
//! - at each SYNC the drive samples its actual values and sends TPDO1 (by default statusword,
//!   position actual, torque actual), at every tenth TPDO2 (velocity actual, current actual:
//!   their transmission types, 0x1800/0x1801 sub 2, counted from the NMT start). What each PDO
//!   carries is its mapping in the dictionary, which a master may change ([`super::pdo`]);
//! - the watchdog: in operation enabled, a period without RPDO (a SYNC without an RPDO before
//!   it, or no SYNC at all, [`DriveNode::missed_sync`]) is counted; the target stays what it
//!   was (as a driver holds its last command); after `watchdog_periods` such periods the drive
//!   faults: zero torque, EMCY 0x8250 (RPDO timeout), error register bit 4 (communication),
//!   0x603F the error code, statusword fault. A fault reset through the controlword (bit 7
//!   rising) clears it with an EMCY of error code 0 ("error reset").
//! - the current limit: a target beyond 0x6072 max torque is limited to it and the statusword's
//!   bit 11 (internal limit active) set, as the DBC protocol's drivers limit and report.
//! - a controlword written by SDO is processed at once.

use super::cia402::{Machine, SW_INTERNAL_LIMIT, SW_REMOTE, State};
use super::od::{AMPS_PER_MILLE, MODE_CST, Object, RAD_PER_INC};
use super::pdo::{self, Mapped, Maps, RPDOS, TPDOS};
use super::sdo::SdoServer;

/// A frame: COB-ID and data.
pub type CoFrame = (u32, Vec<u8>);

/// NMT states of a node (CiA 301 7.3.2), with the byte its heartbeat carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum NmtState {
    PreOperational = 0x7F,
    Operational = 0x05,
    Stopped = 0x04,
}

/// COB-IDs of the predefined connection set (CiA 301 7.3.5).
pub const NMT_COB: u32 = 0x000;
pub const SYNC_COB: u32 = 0x080;
pub const EMCY_COB: u32 = 0x080;
pub const SDO_RX_COB: u32 = 0x600;
pub const SDO_TX_COB: u32 = 0x580;
pub const HEARTBEAT_COB: u32 = 0x700;

/// EMCY error codes (CiA 301 Table 21) a drive sends.
pub mod emcy {
    /// Error reset or no error.
    pub const NO_ERROR: u16 = 0x0000;
    /// RPDO timeout: no RPDO for the watchdog's number of periods.
    pub const RPDO_TIMEOUT: u16 = 0x8250;
    /// PDO not processed due to length error.
    pub const PDO_LENGTH: u16 = 0x8210;
    /// Unexpected SYNC data length.
    pub const SYNC_LENGTH: u16 = 0x8240;
}

/// Error register (0x1001) bits.
const ERR_GENERIC: u8 = 0x01;
const ERR_COMMUNICATION: u8 = 0x10;

/// What a drive did in its last period.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DriveReport {
    pub fault: bool,
    pub enabled: bool,
    pub limited: bool,
    /// Consecutive periods without an RPDO (while enabled).
    pub missed_periods: u32,
    /// NMT stopped.
    pub stopped: bool,
}

#[derive(Debug, Clone)]
pub struct DriveNode {
    pub id: u8,
    pub state: NmtState,
    objects: Vec<Object>,
    pub sdo: SdoServer,
    pub machine: Machine,
    /// RPDO1 received since the last SYNC, as it came (`maps.rpdo` says what it carries; its
    /// length is `maps.rpdo_length`).
    pending: Option<[u8; 8]>,
    /// What the PDOs carry (from the dictionary's mappings, refreshed when one is written).
    maps: Maps,
    watchdog_periods: u32,
    missed: u32,
    /// An RPDO has been taken since the node entered operational: the watchdog counts from
    /// then on (a master that has not begun its cycles is not silent).
    armed: bool,
    limited: bool,
    /// The current applied this period, A.
    applied: f64,
    /// SYNCs since the NMT start (for the TPDOs sent with every n-th).
    syncs: u64,
}

fn le16(b: &[u8]) -> u16 {
    u16::from_le_bytes([b[0], b[1]])
}

impl DriveNode {
    /// A node after power-on (pre-operational, switch on disabled); [`DriveNode::boot`] gives
    /// its boot-up message. It faults after `watchdog_periods` periods without an RPDO.
    pub fn new(objects: &[Object], id: u8, watchdog_periods: u32) -> DriveNode {
        let sdo = SdoServer::new(objects, id);
        DriveNode {
            id,
            state: NmtState::PreOperational,
            objects: objects.to_vec(),
            maps: Maps::of(&sdo),
            sdo,
            machine: Machine::default(),
            pending: None,
            watchdog_periods: watchdog_periods.max(1),
            missed: 0,
            armed: false,
            limited: false,
            applied: 0.0,
            syncs: 0,
        }
    }

    /// The boot-up message (CiA 301: the heartbeat COB-ID with state 0), after which the node
    /// is pre-operational.
    pub fn boot(&mut self) -> CoFrame {
        (self.state, self.armed) = (NmtState::PreOperational, false);
        (HEARTBEAT_COB + u32::from(self.id), vec![0])
    }

    /// The heartbeat frame now.
    pub fn heartbeat(&self) -> CoFrame {
        (HEARTBEAT_COB + u32::from(self.id), vec![self.state as u8])
    }

    /// The producer heartbeat time (0x1017), s; 0: none.
    pub fn heartbeat_period(&self) -> f64 {
        f64::from(self.sdo.get_u32(0x1017, 0)) * 1e-3
    }

    /// 0x1019: the SYNC's counter overflow value (0: SYNC without a counter).
    pub fn sync_overflow(&self) -> u8 {
        self.sdo.get_u32(0x1019, 0) as u8
    }

    /// The COB-ID of a PDO whose communication parameter is at `index`, if the PDO is valid.
    fn pdo_cob(&self, index: u16) -> Option<u32> {
        let v = self.sdo.get_u32(index, 1);
        (v & 0x8000_0000 == 0).then_some(v & 0x7FF)
    }

    fn emcy(&mut self, code: u16) -> CoFrame {
        let register = self.sdo.get_u32(0x1001, 0) as u8;
        let c = code.to_le_bytes();
        (EMCY_COB + u32::from(self.id), vec![c[0], c[1], register, 0, 0, 0, 0, 0])
    }

    fn update_statusword(&mut self) {
        let mut sw = self.machine.state.statusword() | SW_REMOTE;
        if self.limited {
            sw |= SW_INTERNAL_LIMIT;
        }
        self.sdo.set(0x6041, 0, &sw.to_le_bytes());
    }

    /// A controlword (RPDO at a SYNC, or SDO): the state machine, and on leaving a fault the
    /// error cleared with an EMCY "error reset".
    fn controlword(&mut self, cw: u16, out: &mut Vec<CoFrame>) {
        let was_fault = self.machine.state == State::Fault;
        self.machine.controlword(cw);
        if was_fault && self.machine.state != State::Fault {
            self.missed = 0;
            self.sdo.set(0x1001, 0, &[0]);
            self.sdo.set(0x603F, 0, &[0, 0]);
            out.push(self.emcy(emcy::NO_ERROR));
        }
        self.update_statusword();
    }

    fn fault(&mut self, code: u16, out: &mut Vec<CoFrame>) {
        self.machine.fault();
        self.sdo.set(0x1001, 0, &[ERR_GENERIC | ERR_COMMUNICATION]);
        self.sdo.set(0x603F, 0, &code.to_le_bytes());
        out.push(self.emcy(code));
        self.update_statusword();
    }

    /// The watchdog counts periods without an RPDO while the drive is enabled, from its first
    /// RPDO in operational on (as the DBC protocol's drivers count from the first command set
    /// that enables them).
    fn count_missed(&mut self, out: &mut Vec<CoFrame>) {
        if self.state == NmtState::Operational && self.machine.enabled() && self.armed {
            self.missed += 1;
            if self.missed >= self.watchdog_periods {
                self.fault(emcy::RPDO_TIMEOUT, out);
            }
        }
    }

    /// The current this period from the target and the state.
    fn apply(&mut self) {
        let target = self.sdo.get(0x6071, 0).map_or(0, |b| le16(b) as i16);
        let max = self.sdo.get_u32(0x6072, 0).min(i16::MAX as u32) as i16;
        let (raw, limited) =
            if self.machine.enabled() { (target.clamp(-max, max), target.abs() > max) } else { (0, false) };
        self.limited = limited;
        self.applied = f64::from(raw) * AMPS_PER_MILLE;
        self.sdo.set(0x6077, 0, &raw.to_le_bytes());
        self.sdo.set(0x6078, 0, &raw.to_le_bytes());
        self.update_statusword();
    }

    /// The plant's joint angle (rad) and rate (rad/s) now: position and velocity actual.
    pub fn set_actual(&mut self, angle: f64, rate: f64) {
        let inc = |x: f64| (x / RAD_PER_INC).round().clamp(f64::from(i32::MIN), f64::from(i32::MAX)) as i32;
        self.sdo.set(0x6064, 0, &inc(angle).to_le_bytes());
        self.sdo.set(0x606C, 0, &inc(rate).to_le_bytes());
    }

    /// The current applied this period, A.
    pub fn current(&self) -> f64 {
        self.applied
    }

    pub fn report(&self) -> DriveReport {
        DriveReport {
            fault: self.machine.state == State::Fault,
            enabled: self.machine.enabled(),
            limited: self.limited,
            missed_periods: self.missed,
            stopped: self.state == NmtState::Stopped,
        }
    }

    /// The bytes of the objects a PDO maps, in order.
    fn pdo_bytes(&self, objects: &[Mapped]) -> Vec<u8> {
        objects.iter().flat_map(|m| self.sdo.get(m.index, m.sub).unwrap_or(&[]).to_vec()).collect()
    }

    /// A SYNC (the end of a period and the start of the next): take the RPDO received since the
    /// last one (or count it missing), apply, sample, send the TPDOs. `data`: the SYNC's data
    /// (its counter, if 0x1019 asks for one).
    pub fn sync(&mut self, data: &[u8]) -> Vec<CoFrame> {
        let mut out = Vec::new();
        let want = usize::from(self.sync_overflow() >= 2);
        if data.len() != want {
            out.push(self.emcy(emcy::SYNC_LENGTH));
        }
        match self.pending.take() {
            Some(data) => {
                let mut at = 0;
                for m in &self.maps.rpdo {
                    self.sdo.set(m.index, m.sub, &data[at..at + m.bytes]);
                    at += m.bytes;
                }
                if self.maps.rpdo.iter().any(|m| (m.index, m.sub) == (0x6040, 0)) {
                    let cw = self.sdo.get(0x6040, 0).map_or(0, le16);
                    self.controlword(cw, &mut out);
                }
                self.missed = 0;
                self.armed = self.state == NmtState::Operational;
            }
            None => self.count_missed(&mut out),
        }
        self.apply();
        if self.state == NmtState::Operational {
            self.syncs += 1;
            for ((comm, _), map) in TPDOS.iter().zip(&self.maps.tpdo) {
                let every = u64::from(self.sdo.get_u32(*comm, 2).max(1));
                if let Some(cob) = self.pdo_cob(*comm)
                    && self.syncs.is_multiple_of(every)
                {
                    out.push((cob, self.pdo_bytes(map)));
                }
            }
        }
        out
    }

    /// A period that ended without a SYNC: the watchdog counts it.
    pub fn missed_sync(&mut self) -> Vec<CoFrame> {
        let mut out = Vec::new();
        self.count_missed(&mut out);
        self.apply();
        out
    }

    /// What the PDOs carry, read again after a mapping changed; an RPDO taken before is not of
    /// the new mapping and is dropped.
    fn refresh_maps(&mut self) {
        self.maps = Maps::of(&self.sdo);
        self.pending = None;
    }

    /// Reset communication: the communication objects (0x1000-0x1FFF) back to their defaults.
    fn reset_communication(&mut self) {
        let fresh = SdoServer::new(&self.objects, self.id);
        self.sdo.copy_range_from(&fresh, 0x1000..=0x1FFF);
        self.refresh_maps();
    }

    /// A received frame (not a SYNC: [`DriveNode::sync`]); returns the frames to send.
    pub fn on_frame(&mut self, cob: u32, data: &[u8]) -> Vec<CoFrame> {
        let mut out = Vec::new();
        if cob == NMT_COB && data.len() == 2 && (data[1] == 0 || data[1] == self.id) {
            match data[0] {
                0x01 => {
                    if self.state != NmtState::Operational {
                        (self.syncs, self.armed) = (0, false);
                    }
                    self.state = NmtState::Operational;
                }
                0x02 => (self.state, self.armed) = (NmtState::Stopped, false),
                0x80 => (self.state, self.armed) = (NmtState::PreOperational, false),
                // reset node: the whole device back to power-on
                0x81 => {
                    *self = DriveNode::new(&self.objects, self.id, self.watchdog_periods);
                    out.push(self.boot());
                }
                0x82 => {
                    self.reset_communication();
                    out.push(self.boot());
                }
                _ => {}
            }
            return out;
        }
        // SDO in pre-operational and operational only
        if cob == SDO_RX_COB + u32::from(self.id) && self.state != NmtState::Stopped {
            let Ok(req) = <[u8; 8]>::try_from(data) else { return out };
            let r = self.sdo.request_checked(&req, check_write);
            if !(r == [0; 8] && req[0] >> 5 == 4) {
                out.push((SDO_TX_COB + u32::from(self.id), r.to_vec())); // the client's abort is not answered
            }
            match self.sdo.take_written() {
                Some((0x6040, 0)) => {
                    let cw = self.sdo.get(0x6040, 0).map_or(0, le16);
                    self.controlword(cw, &mut out);
                    self.apply();
                }
                Some((index, _)) if Maps::is_mapping(index) => self.refresh_maps(),
                _ => {}
            }
            return out;
        }
        if Some(cob) == self.pdo_cob(RPDOS[0].0) && self.state == NmtState::Operational {
            if data.len() == self.maps.rpdo_length {
                let mut d = [0; 8];
                d[..data.len()].copy_from_slice(data);
                self.pending = Some(d);
            } else {
                out.push(self.emcy(emcy::PDO_LENGTH));
            }
        }
        out
    }
}

/// A master's SDO write the drive refuses beyond the dictionary's types and access: a mode of
/// operation other than cyclic synchronous torque (the only one built; 0x06090030, value range),
/// and what breaks the PDO configuration's rules ([`pdo::check_write`]).
fn check_write(sdo: &SdoServer, index: u16, sub: u8, data: &[u8]) -> Result<(), u32> {
    if (index, sub) == (0x6060, 0) && data != [MODE_CST as u8] {
        return Err(super::sdo::abort::VALUE_RANGE);
    }
    pdo::check_write(sdo, index, sub, data)
}

#[cfg(test)]
mod tests {
    use super::super::cia402::{CW_ENABLE_OPERATION, CW_FAULT_RESET, CW_QUICK_STOP, CW_SHUTDOWN, CW_SWITCH_ON};
    use super::super::od::dictionary;
    use super::super::sdo::{download_request, upload_request};
    use super::*;

    fn node() -> DriveNode {
        DriveNode::new(&dictionary(1.0, 10.0), 5, 2)
    }

    fn rpdo(cw: u16, target: i16) -> Vec<u8> {
        [cw.to_le_bytes(), target.to_le_bytes()].concat()
    }

    fn statusword(n: &DriveNode) -> u16 {
        n.sdo.get_u32(0x6041, 0) as u16
    }

    /// A node operational and enabled through SDO, as the master starts it.
    fn enabled() -> DriveNode {
        let mut n = node();
        n.on_frame(NMT_COB, &[0x01, 0]);
        for cw in [CW_SHUTDOWN, CW_SWITCH_ON, CW_ENABLE_OPERATION] {
            n.on_frame(0x605, &download_request(0x6040, 0, &cw.to_le_bytes()));
        }
        assert_eq!(n.machine.state, State::OperationEnabled);
        n
    }

    #[test]
    fn nmt_states_heartbeat_and_sdo_of_a_node() {
        let mut n = node();
        assert_eq!(n.boot(), (0x705, vec![0]));
        assert_eq!(n.heartbeat(), (0x705, vec![0x7F]));
        assert_eq!(n.heartbeat_period(), 0.1);
        // start all nodes, then stop node 5
        assert!(n.on_frame(NMT_COB, &[0x01, 0]).is_empty());
        assert_eq!(n.state, NmtState::Operational);
        let up = upload_request(0x1000, 0);
        assert_eq!(n.on_frame(0x605, &up)[0].0, 0x585);
        assert!(n.on_frame(NMT_COB, &[0x02, 6]).is_empty() && n.state == NmtState::Operational);
        n.on_frame(NMT_COB, &[0x02, 5]);
        assert_eq!(n.state, NmtState::Stopped);
        assert!(n.on_frame(0x605, &up).is_empty(), "no SDO when stopped");
        // a written heartbeat time survives nothing: reset communication restores it
        n.on_frame(NMT_COB, &[0x80, 5]);
        n.on_frame(0x605, &download_request(0x1017, 0, &500u16.to_le_bytes()));
        assert_eq!(n.heartbeat_period(), 0.5);
        assert_eq!(n.on_frame(NMT_COB, &[0x82, 5]), vec![(0x705, vec![0])]);
        assert_eq!((n.state, n.heartbeat_period()), (NmtState::PreOperational, 0.1));
        // reset node: the drive's state machine too
        let mut n = enabled();
        assert_eq!(n.on_frame(NMT_COB, &[0x81, 0]), vec![(0x705, vec![0])]);
        assert_eq!(n.machine.state, State::SwitchOnDisabled);
    }

    #[test]
    fn sync_takes_the_rpdo_applies_and_sends_both_tpdos() {
        let mut n = enabled();
        n.set_actual(0.123456, -0.5);
        assert!(n.on_frame(0x205, &rpdo(CW_ENABLE_OPERATION, 250)).is_empty());
        assert_eq!(n.current(), 0.0, "a synchronous RPDO acts at the SYNC");
        for _ in 0..9 {
            n.on_frame(0x205, &rpdo(CW_ENABLE_OPERATION, 250));
            assert_eq!(n.sync(&[]).len(), 1, "TPDO1 only");
        }
        let out = n.sync(&[]);
        assert_eq!(n.current(), 2.5);
        assert_eq!(out.len(), 2, "the tenth SYNC: TPDO1 and TPDO2");
        let (cob, d) = &out[0];
        assert_eq!(*cob, 0x185);
        assert_eq!(u16::from_le_bytes([d[0], d[1]]) & 0x6F, 0x27, "operation enabled");
        assert_eq!(i32::from_le_bytes([d[2], d[3], d[4], d[5]]), 12346);
        assert_eq!(i16::from_le_bytes([d[6], d[7]]), 250);
        let (cob, d) = &out[1];
        assert_eq!((*cob, d.len()), (0x285, 6));
        assert_eq!(i32::from_le_bytes([d[0], d[1], d[2], d[3]]), -50000);
        assert_eq!(i16::from_le_bytes([d[4], d[5]]), 250);
        // a target beyond 0x6072 is limited and flagged (bit 11), as the DBC drivers do
        n.on_frame(0x205, &rpdo(CW_ENABLE_OPERATION, -1500));
        n.sync(&[]);
        assert_eq!(n.current(), -10.0);
        assert!(n.report().limited && statusword(&n) & (1 << 11) != 0);
        // no PDOs before NMT start
        let mut p = node();
        assert!(p.sync(&[]).is_empty());
        assert!(p.on_frame(0x205, &rpdo(CW_ENABLE_OPERATION, 1)).is_empty() && p.pending.is_none());
    }

    #[test]
    fn the_watchdog_faults_with_an_emcy_and_a_fault_reset_clears_it() {
        let mut n = enabled();
        n.on_frame(0x205, &rpdo(CW_ENABLE_OPERATION, 300));
        n.sync(&[]);
        // one period without RPDO: the last target is held
        let out = n.sync(&[]);
        assert_eq!((n.current(), n.report().missed_periods), (3.0, 1));
        assert!(out.iter().all(|(c, _)| *c != 0x85));
        // the second: fault, EMCY 0x8250 with the error register's communication bit, zero torque
        let out = n.missed_sync();
        assert_eq!(out, vec![(0x85, vec![0x50, 0x82, 0x11, 0, 0, 0, 0, 0])]);
        assert_eq!(n.current(), 0.0);
        assert_eq!(n.machine.state, State::Fault);
        assert_eq!(n.sdo.get_u32(0x603F, 0), 0x8250);
        // RPDOs coming back do not restart the drive
        n.on_frame(0x205, &rpdo(CW_ENABLE_OPERATION, 300));
        n.sync(&[]);
        assert_eq!((n.current(), n.machine.state), (0.0, State::Fault));
        // fault reset (bit 7 rising): EMCY "error reset", switch on disabled, then enable again
        n.on_frame(0x205, &rpdo(CW_FAULT_RESET, 0));
        let out = n.sync(&[]);
        assert_eq!(out[0], (0x85, vec![0, 0, 0, 0, 0, 0, 0, 0]));
        assert_eq!(n.machine.state, State::SwitchOnDisabled);
        for cw in [CW_SHUTDOWN, CW_ENABLE_OPERATION] {
            n.on_frame(0x205, &rpdo(cw, 300));
            n.sync(&[]);
        }
        assert_eq!(n.current(), 3.0);
        // quick stop: zero torque at once, back with enable operation
        n.on_frame(0x205, &rpdo(CW_QUICK_STOP, 300));
        n.sync(&[]);
        assert_eq!((n.current(), n.machine.state), (0.0, State::QuickStopActive));
    }

    #[test]
    fn the_watchdog_is_not_armed_before_operation_enabled() {
        let mut n = node();
        n.on_frame(NMT_COB, &[0x01, 0]);
        for _ in 0..5 {
            assert!(n.missed_sync().is_empty());
        }
        assert_eq!(n.machine.state, State::SwitchOnDisabled);
    }

    #[test]
    fn the_watchdog_counts_from_the_first_rpdo_in_operational() {
        // enabled by SDO at the master's start-up, the drive waits for the master's first
        // cycle however long (the controller waits for its sensors first); from its first RPDO
        // on, two periods without one fault it; a new NMT start waits again
        let mut n = enabled();
        for _ in 0..5 {
            assert!(n.missed_sync().is_empty() && n.sync(&[]).iter().all(|(c, _)| *c != 0x85));
        }
        assert_eq!((n.machine.state, n.report().missed_periods), (State::OperationEnabled, 0));
        n.on_frame(0x205, &rpdo(CW_ENABLE_OPERATION, 300));
        n.sync(&[]);
        n.missed_sync();
        assert_eq!(n.missed_sync()[0].0, 0x85);
        assert_eq!(n.machine.state, State::Fault);
        let mut n = enabled();
        n.on_frame(0x205, &rpdo(CW_ENABLE_OPERATION, 300));
        n.sync(&[]);
        n.on_frame(NMT_COB, &[0x80, 0]);
        n.on_frame(NMT_COB, &[0x01, 0]);
        for _ in 0..5 {
            assert!(n.missed_sync().is_empty());
        }
    }

    #[test]
    fn only_cyclic_synchronous_torque_mode_is_taken() {
        let mut n = node();
        let answer =
            |n: &mut DriveNode, mode: i8| n.on_frame(0x605, &download_request(0x6060, 0, &[mode as u8]))[0].1.clone();
        assert_eq!(answer(&mut n, 8)[..4], [0x80, 0x60, 0x60, 0], "CSP refused");
        assert_eq!(u32::from_le_bytes(answer(&mut n, 8)[4..].try_into().unwrap()), 0x0609_0030);
        assert_eq!(answer(&mut n, MODE_CST)[0], 0x60);
        assert_eq!(n.sdo.get_u32(0x6060, 0), MODE_CST as u32);
    }

    #[test]
    fn a_master_s_mapping_is_what_the_pdos_carry() {
        let mut n = enabled();
        let sdo = |n: &mut DriveNode, index: u16, sub: u8, data: &[u8]| {
            let out = n.on_frame(0x605, &download_request(index, sub, data));
            assert_eq!(out[0].1[0], 0x60, "{index:04X}/{sub}: {:02X?}", out[0].1);
        };
        // TPDO1: statusword and velocity actual (CiA 301's procedure)
        sdo(&mut n, 0x1800, 1, &0x8000_0185u32.to_le_bytes());
        sdo(&mut n, 0x1A00, 0, &[0]);
        sdo(&mut n, 0x1A00, 1, &0x6041_0010u32.to_le_bytes());
        sdo(&mut n, 0x1A00, 2, &0x606C_0020u32.to_le_bytes());
        sdo(&mut n, 0x1A00, 0, &[2]);
        sdo(&mut n, 0x1800, 1, &0x0000_0185u32.to_le_bytes());
        // RPDO1: the target torque alone (the controlword stays what the SDO made it)
        sdo(&mut n, 0x1400, 1, &0x8000_0205u32.to_le_bytes());
        sdo(&mut n, 0x1600, 0, &[0]);
        sdo(&mut n, 0x1600, 1, &0x6071_0010u32.to_le_bytes());
        sdo(&mut n, 0x1600, 0, &[1]);
        sdo(&mut n, 0x1400, 1, &0x0000_0205u32.to_le_bytes());
        n.set_actual(0.0, -0.5);
        assert_eq!(n.on_frame(0x205, &rpdo(CW_ENABLE_OPERATION, 250))[0].1[..2], [0x10, 0x82], "4 bytes: EMCY");
        assert!(n.on_frame(0x205, &200i16.to_le_bytes()).is_empty());
        let out = n.sync(&[]);
        assert_eq!(n.current(), 2.0);
        assert_eq!(n.machine.state, State::OperationEnabled);
        let (cob, d) = &out[0];
        assert_eq!((*cob, d.len()), (0x185, 6));
        assert_eq!(u16::from_le_bytes([d[0], d[1]]) & 0x6F, 0x27);
        assert_eq!(i32::from_le_bytes([d[2], d[3], d[4], d[5]]), -50000);
        // reset communication: the default mappings again
        n.on_frame(NMT_COB, &[0x82, 5]);
        assert_eq!(pdo::length(&n.sdo, 0x1A00), 8);
        assert_eq!(pdo::length(&n.sdo, 0x1600), 4);
    }

    #[test]
    fn sync_counter_and_pdo_lengths_are_checked() {
        let mut n = enabled();
        n.on_frame(0x605, &download_request(0x1019, 0, &[240]));
        // a SYNC without its counter: EMCY 0x8240 (it still ends the period)
        n.on_frame(0x205, &rpdo(CW_ENABLE_OPERATION, 1));
        let out = n.sync(&[]);
        assert_eq!(out[0].0, 0x85);
        assert_eq!(&out[0].1[..2], &[0x40, 0x82]);
        n.on_frame(0x205, &rpdo(CW_ENABLE_OPERATION, 1));
        assert!(n.sync(&[7]).iter().all(|(c, _)| *c != 0x85));
        // an RPDO of the wrong length: EMCY 0x8210, not taken
        let out = n.on_frame(0x205, &[0x0F, 0, 1]);
        assert_eq!(out, vec![(0x85, vec![0x10, 0x82, 0, 0, 0, 0, 0, 0])]);
        assert!(n.pending.is_none());
        // a PDO disabled through its COB-ID's bit 31 is neither taken nor sent
        n.on_frame(0x605, &download_request(0x1800, 1, &(0x8000_0185u32).to_le_bytes()));
        n.on_frame(0x205, &rpdo(CW_ENABLE_OPERATION, 1));
        assert!(n.sync(&[1]).is_empty(), "no TPDO1 (and TPDO2 only with the tenth SYNC)");
    }
}
