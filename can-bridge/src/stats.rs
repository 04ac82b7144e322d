//! What a run did: the reception counts of each message, the timing figures, and the summary a
//! run returns (written as JSON by `--summary`). The transport, the pacing and the role each fill
//! their part of it.

use std::collections::BTreeMap;

use crate::codec::Reject;
use crate::drive_fault::FaultStats;
use crate::sensor_loss::OnSensorLoss;

/// Reception counts of one message.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct MessageStats {
    pub accepted: u64,
    /// Frames missing between accepted ones (cycles skipped by the freshness value).
    pub lost: u64,
    pub wrong_length: u64,
    pub bad_checksum: u64,
    pub repeated_counter: u64,
    pub stale_counter: u64,
    /// Real time: frames before the sender's cycle was known.
    pub no_freshness: u64,
}

impl MessageStats {
    /// Count one rejected frame under its reason.
    pub fn count(&mut self, r: Reject) {
        match r {
            Reject::WrongLength => self.wrong_length += 1,
            Reject::BadChecksum => self.bad_checksum += 1,
            Reject::RepeatedCounter => self.repeated_counter += 1,
            Reject::StaleCounter => self.stale_counter += 1,
            Reject::NoFreshness => self.no_freshness += 1,
        }
    }

    pub fn rejected(&self) -> u64 {
        self.wrong_length + self.bad_checksum + self.repeated_counter + self.stale_counter + self.no_freshness
    }
}

/// The CANopen side's counts (`--drives canopen`).
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct CanOpenStats {
    /// SYNCs taken (robot) and those of another cycle or a second one in a cycle (lockstep).
    pub syncs: u64,
    pub stale_syncs: u64,
    /// Robot: periods that ended without a SYNC.
    pub missed_syncs: u64,
    pub rpdos: u64,
    pub sdo_requests: u64,
    pub nmt_commands: u64,
    /// EMCY messages sent (robot) or received (controller).
    pub emergencies: u64,
    /// Controller: TPDO1s whose statusword showed a fault; PDOs of a wrong length.
    pub fault_statuswords: u64,
    pub bad_pdo_length: u64,
}

/// Real time, controller: the cycles after the first complete sensor set whose set was not
/// complete (some of the robot's frames of the period had not come), so that the FMU ran on the
/// values it was given before; the longest run of such cycles, from which cycle; and what the
/// controller's `--on-sensor-loss` made of them ([`crate::sensor_loss`]).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct HeldSensorCycles {
    pub total: u64,
    pub longest: u64,
    pub longest_from_cycle: u64,
    /// Of `total`, the cycles the controller itself began late, right after the previous one
    /// (catching up after its own stall; they do not count towards the timeout).
    pub late: u64,
    pub policy: OnSensorLoss,
    pub timeout_periods: u64,
    /// Policy stop: the message the run ended with.
    pub stopped_by: Option<String>,
}

/// Timing figures (realtime mode), in seconds.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Timing {
    pub deadline_misses: u64,
    /// Cycles of a catch-up (after the node was stalled) whose set was not sent: at most one
    /// set per period of wall time goes out ([`crate::pacing::Realtime`]).
    pub sets_not_sent: u64,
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
    /// From the FMU's initialisation to t = 0 (not in `wall_time_s`): the start-up on the bus
    /// (CANopen drives booted and configured) and, for a real-time node that waits for its
    /// peer ([`crate::role::Role::waits_for_peer`]), the wait for the peer's first frames.
    pub start_wait_s: f64,
    /// Robot: the cycle in which the controller's last set came (its run ended), if it did.
    pub controller_ended_at: Option<u64>,
    /// The run ended with its peer's ([`crate::role::Role::peer_ended`]: the robot under
    /// `--end-with-controller`).
    pub ended_with_peer: bool,
    pub messages: BTreeMap<String, MessageStats>,
    pub rejected_total: u64,
    /// Frames with an identifier outside this node's receive set.
    pub unknown_id: u64,
    /// Remote (RTR) frames and error frames received (they carry no signals; never used).
    pub remote_frames: u64,
    pub error_frames: u64,
    /// Lockstep: cycles whose set did not arrive within the timeout (robot side).
    pub peer_timeouts: u64,
    /// Lockstep: times the start-up frames (cycles 0 and 1) were repeated while waiting.
    pub startup_repeats: u64,
    /// Lockstep: sets whose heartbeat (robot) or status (controller) named another cycle than
    /// the node's own; such a set is treated as missing.
    pub cycle_mismatches: u64,
    pub timing: Option<Timing>,
    /// Robot: periods with the watchdog fault set, the first such cycle, periods limited.
    pub watchdog_fault_periods: u64,
    pub first_watchdog_fault_cycle: Option<u64>,
    pub current_limited_periods: u64,
    /// Controller: status frames from the drivers that reported a watchdog fault.
    pub drivers_reported_fault: u64,
    /// `--drives canopen`: the CANopen side's counts.
    pub canopen: Option<CanOpenStats>,
    /// Controller: the drives' faults and what was done about them (`--on-drive-fault`).
    pub drive_faults: Option<FaultStats>,
    /// Controller, real time: cycles that ran on held sensor values.
    pub held_sensor_cycles: Option<HeldSensorCycles>,
    /// The run was ended early by a signal (SIGINT/SIGTERM) after `cycles` cycles.
    pub stopped_early: bool,
}

/// Samples of a duration, s: their mean, 99th percentile and maximum.
#[derive(Debug, Clone, Default)]
pub struct Samples(Vec<f64>);

/// The figures of a set of [`Samples`] (all 0 without samples).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Spread {
    pub mean: f64,
    pub p99: f64,
    pub max: f64,
}

impl Samples {
    pub fn push(&mut self, x: f64) {
        self.0.push(x);
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    pub fn spread(&self) -> Spread {
        let mut v = self.0.clone();
        if v.is_empty() {
            return Spread::default();
        }
        v.sort_by(f64::total_cmp);
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let p99 = v[((v.len() - 1) as f64 * 0.99).round() as usize];
        Spread { mean, p99, max: v[v.len() - 1] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_of_samples() {
        assert_eq!(Samples::default().spread(), Spread::default());
        let mut s = Samples::default();
        for x in (1..=200).rev() {
            s.push(f64::from(x));
        }
        let sp = s.spread();
        assert_eq!((sp.mean, sp.p99, sp.max), (100.5, 198.0, 200.0));
    }
}
