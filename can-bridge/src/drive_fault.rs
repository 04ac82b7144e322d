//! What the controller does when its drives report a fault during a run (`--on-drive-fault`).
//!
//! A drive faults when its commands stop coming for the watchdog's number of periods (the DBC
//! protocol's `watchdog_fault` in the driver status, or a CiA 402 drive's statusword in fault with
//! its EMCY). The fault latches: the drive applies zero current until its controller
//! acknowledges it. One [`FaultWatch`] per controller (the DBC role, or the CANopen master) sees
//! each drive's report once per cycle and decides by the policy:
//!
//! - [`OnDriveFault::Stop`] (the default): the run ends at the cycle the fault is seen, before
//!   the FMU steps on it, and the bridge exits non-zero with a message naming the drive, the
//!   cycle and the cause (the log and the summary are written first). A fault mid-run means the
//!   run's result is not the experiment's, and on real drives the safe reaction is the
//!   operator's, not the bridge's.
//! - [`OnDriveFault::Reset`]: the controller acknowledges the fault and enables the drive
//!   again (DBC: one command set with `enable` = 0, then `enable` = 1; CiA 402: a fault reset, a
//!   rising edge of controlword bit 7, then shutdown and enable operation as the statusword
//!   confirms each state). Each fault and each recovery is written to standard error and
//!   counted.
//! - [`OnDriveFault::Continue`]: nothing is acknowledged; the drive stays at zero current for
//!   the rest of the run (the fault is written to standard error and counted).

/// The policy (`--on-drive-fault`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum OnDriveFault {
    /// End the run at the fault with a non-zero exit.
    #[default]
    Stop,
    /// Acknowledge the fault and enable the drive again.
    Reset,
    /// Leave the drive faulted and run on.
    Continue,
}

/// The faults a controller saw, for the run summary.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct FaultStats {
    pub policy: OnDriveFault,
    /// Times a drive went into fault.
    pub faults: u64,
    /// Faults acknowledged (policy reset).
    pub acknowledged: u64,
    /// Faulted drives that were enabled again.
    pub recovered: u64,
    /// The first fault's cycle.
    pub first_fault_cycle: Option<u64>,
    /// Policy stop: the message the run ended with.
    pub stopped_by: Option<String>,
}

/// One drive as the watch sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Seen {
    Running,
    /// In fault since this cycle.
    Faulted(u64),
    /// The fault was acknowledged at the cycle; waiting for the drive to run again.
    Recovering(u64),
}

/// The fault reports of a controller's drives, cycle by cycle.
#[derive(Debug, Clone)]
pub struct FaultWatch {
    labels: Vec<String>,
    seen: Vec<Seen>,
    stats: FaultStats,
}

impl FaultWatch {
    /// A watch over the drives named `labels` (e.g. "drive 7", "the motor drivers").
    pub fn new(policy: OnDriveFault, labels: Vec<String>) -> FaultWatch {
        let seen = vec![Seen::Running; labels.len()];
        FaultWatch { labels, seen, stats: FaultStats { policy, ..FaultStats::default() } }
    }

    /// Drive `i`'s report of cycle `k`: in fault (`cause` says how it shows) or not. While a
    /// reset is under way the caller reports the drive in fault until it runs again.
    pub fn report(&mut self, k: u64, i: usize, faulted: bool, cause: impl FnOnce() -> String) {
        let label = &self.labels[i];
        self.seen[i] = match (self.seen[i], faulted) {
            (Seen::Running, true) => {
                self.stats.faults += 1;
                self.stats.first_fault_cycle.get_or_insert(k);
                let what = format!("fault of {label} at cycle {k} ({})", cause());
                match self.stats.policy {
                    OnDriveFault::Stop => {
                        let message = format!(
                            "{what}: the run stops (--on-drive-fault stop; `reset` acknowledges it and enables the \
                             drive again, `continue` runs on with the drive at zero current)"
                        );
                        self.stats.stopped_by.get_or_insert(message);
                    }
                    OnDriveFault::Reset => eprintln!("can-bridge: {what}: acknowledging it (--on-drive-fault reset)"),
                    OnDriveFault::Continue => {
                        eprintln!("can-bridge: {what}: it stays at zero current (--on-drive-fault continue)")
                    }
                }
                Seen::Faulted(k)
            }
            (Seen::Faulted(since) | Seen::Recovering(since), false) => {
                if self.stats.policy == OnDriveFault::Reset {
                    self.stats.recovered += 1;
                    eprintln!("can-bridge: {label} recovered at cycle {k} (in fault from cycle {since})");
                }
                Seen::Running
            }
            (s, _) => s,
        };
    }

    /// Is drive `i` to be acknowledged now (policy reset, in fault and not yet acknowledged)?
    /// Counts the acknowledgement once per fault when `k` is the cycle it is sent in.
    pub fn acknowledge(&mut self, k: u64, i: usize) -> bool {
        match (self.stats.policy, self.seen[i]) {
            (OnDriveFault::Reset, Seen::Faulted(_)) => {
                self.stats.acknowledged += 1;
                self.seen[i] = Seen::Recovering(k);
                true
            }
            _ => false,
        }
    }

    /// Is drive `i` between its fault and running again (policy reset: its acknowledgement and
    /// re-enabling are under way)?
    pub fn recovering(&self, i: usize) -> bool {
        self.stats.policy == OnDriveFault::Reset && self.seen[i] != Seen::Running
    }

    /// Policy stop: why the run is to end now.
    pub fn stop(&self) -> Option<&str> {
        self.stats.stopped_by.as_deref()
    }

    pub fn stats(&self) -> &FaultStats {
        &self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn watch(policy: OnDriveFault) -> FaultWatch {
        FaultWatch::new(policy, vec!["drive 1".into(), "drive 2".into()])
    }

    #[test]
    fn stop_names_the_drive_the_cycle_and_the_cause_once() {
        let mut w = watch(OnDriveFault::Stop);
        w.report(4, 0, false, || unreachable!());
        assert!(w.stop().is_none());
        w.report(5, 1, true, || "EMCY 0x8250".into());
        w.report(5, 0, true, || "EMCY 0x8250".into());
        let m = w.stop().unwrap();
        assert!(m.starts_with("fault of drive 2 at cycle 5 (EMCY 0x8250): the run stops"), "{m}");
        assert!(!w.acknowledge(6, 1), "stop acknowledges nothing");
        assert_eq!((w.stats().faults, w.stats().first_fault_cycle), (2, Some(5)));
    }

    #[test]
    fn reset_acknowledges_each_fault_once_and_counts_the_recovery() {
        let mut w = watch(OnDriveFault::Reset);
        w.report(10, 0, true, || "watchdog".into());
        assert!(w.recovering(0) && !w.recovering(1));
        assert!(w.acknowledge(11, 0));
        assert!(!w.acknowledge(12, 0), "acknowledged already");
        w.report(12, 0, true, || unreachable!("the same fault"));
        assert!(w.recovering(0));
        w.report(13, 0, false, || unreachable!());
        assert!(!w.recovering(0));
        // a second fault is a new one
        w.report(20, 0, true, || "watchdog".into());
        assert!(w.acknowledge(21, 0));
        let s = w.stats();
        assert_eq!((s.faults, s.acknowledged, s.recovered, s.first_fault_cycle), (2, 2, 1, Some(10)));
        assert!(w.stop().is_none());
    }

    #[test]
    fn continue_neither_stops_nor_acknowledges() {
        let mut w = watch(OnDriveFault::Continue);
        w.report(3, 0, true, || "watchdog".into());
        assert!(!w.acknowledge(4, 0) && !w.recovering(0) && w.stop().is_none());
        assert_eq!(w.stats().faults, 1);
    }
}
