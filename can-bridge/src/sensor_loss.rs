//! What the controller does in real time when its robot's sensor frames stop coming
//! (`--on-sensor-loss`, `--sensor-timeout`).
//!
//! In real time the controller wakes at each tick and steps on the newest valid frame of each
//! message. When the robot's frames of a period did not all come, the FMU steps on the values
//! it was given before ("held"). A few such cycles are jitter; a run of them means the robot
//! (or the bus) is gone, and a controller stepping on its last sensor values then integrates
//! errors that are not there (the LQI integrators wind up) while it keeps commanding currents.
//! The policy decides:
//!
//! - [`OnSensorLoss::Stop`] (the default): when `--sensor-timeout` consecutive cycles (default
//!   2 periods, the shipped drivers' watchdog: the bound the robot holds its controller to) ran
//!   on held values, the run ends at that cycle, before the FMU steps on it, and the bridge
//!   exits non-zero with one line naming the cycles (log and summary are written first). The
//!   controller's frames stop with it, so the drives' watchdog takes their currents to zero.
//! - [`OnSensorLoss::Continue`]: the run goes on, on held values; the cycles are counted and
//!   the bridge warns at the end.
//!
//! A cycle the controller itself began late (right after the previous one, its tick past, within a
//! period of its last cycle that kept time: the catch-up after the process was stalled,
//! [`crate::pacing::Realtime`]) is counted as held when its set is incomplete, but it is the
//! controller's lateness, not the robot's silence: it neither extends nor ends a run of lost
//! cycles. A controller that overruns every period still keeps the count (its cycles are a
//! period apart).

use crate::stats::HeldSensorCycles;

/// The policy (`--on-sensor-loss`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum OnSensorLoss {
    /// End the run with a non-zero exit after the timeout.
    #[default]
    Stop,
    /// Run on held values (counted, warned of at the end).
    Continue,
}

/// The policy and its timeout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SensorLoss {
    pub policy: OnSensorLoss,
    /// Consecutive cycles on held values (the controller on time) that count as a lost robot.
    pub timeout_periods: u64,
}

/// The shipped drivers' watchdog, in periods (`driver.watchdog_periods` of the shipped
/// mappings): the default timeout, so that both sides hold each other to the same bound.
pub const DEFAULT_TIMEOUT_PERIODS: u64 = 2;

impl Default for SensorLoss {
    fn default() -> Self {
        SensorLoss { policy: OnSensorLoss::Stop, timeout_periods: DEFAULT_TIMEOUT_PERIODS }
    }
}

/// The cycles without a fresh sensor set (real time), counted from the first complete set.
#[derive(Debug, Clone)]
pub struct HeldWatch {
    seen_one: bool,
    /// Length of the current run of held cycles, and the cycles of it the controller was on
    /// time for (the robot's silence).
    run: u64,
    silent: u64,
    silent_from: u64,
    /// The figures, with the policy and its timeout.
    stats: HeldSensorCycles,
}

impl HeldWatch {
    pub fn new(loss: SensorLoss) -> HeldWatch {
        let stats = HeldSensorCycles {
            policy: loss.policy,
            timeout_periods: loss.timeout_periods,
            ..HeldSensorCycles::default()
        };
        HeldWatch { seen_one: false, run: 0, silent: 0, silent_from: 0, stats }
    }

    /// Cycle `k`: its set was `fresh` (every message came) or not; the controller began it
    /// `late` (see the module's text) or not.
    pub fn cycle(&mut self, k: u64, fresh: bool, late: bool) {
        if fresh {
            self.seen_one = true;
            (self.run, self.silent) = (0, 0);
            return;
        }
        if !self.seen_one {
            return;
        }
        let s = &mut self.stats;
        s.total += 1;
        self.run += 1;
        if self.run > s.longest {
            (s.longest, s.longest_from_cycle) = (self.run, k + 1 - self.run);
        }
        if late {
            s.late += 1;
            return;
        }
        if self.silent == 0 {
            self.silent_from = k;
        }
        self.silent += 1;
        if self.silent >= s.timeout_periods && s.policy == OnSensorLoss::Stop {
            let (silent, from, timeout) = (self.silent, self.silent_from, s.timeout_periods);
            s.stopped_by.get_or_insert_with(|| {
                format!(
                    "the robot's sensor frames did not come for {} periods (cycles {}..={k}): the run stops \
                     (--on-sensor-loss stop, --sensor-timeout {}; did the robot's run end first? `continue` runs on \
                     held values)",
                    silent, from, timeout
                )
            });
        }
    }

    /// Policy stop: why the run is to end now.
    pub fn stop(&self) -> Option<&str> {
        self.stats.stopped_by.as_deref()
    }

    /// The figures, once a complete set was seen (before that the robot was not there yet).
    pub fn stats(&self) -> Option<&HeldSensorCycles> {
        self.seen_one.then_some(&self.stats)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn watch(policy: OnSensorLoss, timeout_periods: u64) -> HeldWatch {
        HeldWatch::new(SensorLoss { policy, timeout_periods })
    }

    #[test]
    fn nothing_counts_before_the_first_complete_set() {
        let mut w = watch(OnSensorLoss::Stop, 2);
        for k in 0..10 {
            w.cycle(k, false, false);
        }
        assert!(w.stats().is_none() && w.stop().is_none());
        w.cycle(10, true, false);
        assert_eq!(w.stats().unwrap().total, 0);
    }

    #[test]
    fn stop_ends_at_the_timeouts_cycle_and_names_the_cycles() {
        let mut w = watch(OnSensorLoss::Stop, 3);
        w.cycle(0, true, false);
        w.cycle(1, false, false);
        w.cycle(2, false, false);
        assert!(w.stop().is_none(), "two held cycles are under the timeout of 3");
        w.cycle(3, true, false);
        w.cycle(4, false, false);
        w.cycle(5, false, false);
        assert!(w.stop().is_none(), "the fresh set at 3 began a new count");
        w.cycle(6, false, false);
        let m = w.stop().unwrap();
        assert!(m.starts_with("the robot's sensor frames did not come for 3 periods (cycles 4..=6)"), "{m}");
        let s = w.stats().unwrap();
        assert_eq!((s.total, s.longest, s.longest_from_cycle, s.late), (5, 3, 4, 0));
    }

    #[test]
    fn the_controllers_own_late_cycles_do_not_count_as_a_lost_robot() {
        // a stall of the controller: on resume its pacing runs the missed cycles back to back;
        // the first takes the robot's newest frames, the rest find nothing new
        let mut w = watch(OnSensorLoss::Stop, 2);
        w.cycle(0, true, false);
        w.cycle(1, true, true);
        for k in 2..100 {
            w.cycle(k, false, true);
        }
        assert!(w.stop().is_none());
        w.cycle(100, false, false);
        assert!(w.stop().is_none(), "one held cycle on time");
        w.cycle(101, true, false);
        let s = w.stats().unwrap();
        assert_eq!((s.total, s.late, s.longest), (99, 98, 99));
    }

    #[test]
    fn continue_counts_and_never_stops() {
        let mut w = watch(OnSensorLoss::Continue, 2);
        w.cycle(0, true, false);
        for k in 1..50 {
            w.cycle(k, false, false);
        }
        assert!(w.stop().is_none());
        assert_eq!(w.stats().unwrap().longest, 49);
    }
}
