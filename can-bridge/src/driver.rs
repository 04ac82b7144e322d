//! The motor-driver behaviour the robot side stands in for: current limit, enable, watchdog.
//!
//! Per control period the drivers get either a valid command set (every command message of the
//! cycle arrived with a good checksum and counter) or nothing:
//! - a valid set resets the missed-period count; each command is limited to ±`current_limit`;
//! - without one, the count grows while the drivers are enabled (the last valid set had
//!   `enable` = 1: a robot powered up before its controller does not trip, nor do drivers that
//!   their controller disabled as its run ended, as CiA 402 drives count only in operation
//!   enabled) and the drivers hold their last currents; when it reaches `watchdog_periods` they
//!   latch the watchdog fault and apply zero current;
//! - the heartbeat's `enable` = 0 forces zero current. A latched fault is cleared only by a
//!   valid command set with `enable` = 0 (the controller acknowledges and disables), after which
//!   `enable` = 1 drives again: a drive never restarts by itself after losing its controller.

use crate::mapping::DriverConfig;

/// What the drivers did in one period.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct DriverStatus {
    pub watchdog_fault: bool,
    pub disabled: bool,
    pub current_limited: bool,
    /// Consecutive periods without a valid command set.
    pub missed_periods: u32,
}

#[derive(Debug, Clone)]
pub struct Drivers {
    cfg: DriverConfig,
    applied: Vec<f64>,
    /// The last valid set's `enable`.
    enabled: bool,
    status: DriverStatus,
}

impl Drivers {
    pub fn new(cfg: DriverConfig, channels: usize) -> Drivers {
        Drivers {
            cfg,
            applied: vec![0.0; channels],
            enabled: false,
            status: DriverStatus { disabled: true, ..DriverStatus::default() },
        }
    }

    /// One period: `commands` (A) with the heartbeat's `enable`, or `None` without a valid set.
    /// Returns the currents to apply (A).
    pub fn period(&mut self, commands: Option<(&[f64], bool)>) -> &[f64] {
        let mut limited = false;
        // The status bit says what the DBC says: the heartbeat's enable is 0 or missing in this
        // period (the drivers may still hold the last currents for a missed period).
        self.status.disabled = !commands.is_some_and(|(_, enable)| enable);
        match commands {
            Some((cmd, enable)) => {
                debug_assert_eq!(cmd.len(), self.applied.len());
                self.status.missed_periods = 0;
                if !enable {
                    // disabling acknowledges a latched fault
                    self.status.watchdog_fault = false;
                }
                self.enabled = enable;
                for (a, &c) in self.applied.iter_mut().zip(cmd) {
                    let lim = self.cfg.current_limit;
                    limited |= c.abs() > lim;
                    *a = c.clamp(-lim, lim);
                }
            }
            None if !self.enabled => {}
            None => {
                self.status.missed_periods = self.status.missed_periods.saturating_add(1);
                if self.status.missed_periods >= self.cfg.watchdog_periods {
                    self.status.watchdog_fault = true;
                }
            }
        }
        self.status.current_limited = limited;
        if self.status.watchdog_fault || !self.enabled {
            self.applied.fill(0.0);
        }
        &self.applied
    }

    /// A period without a command set that this side began late, catching up after its own
    /// stall ([`crate::transport::RxSet::late`]): its controller was not silent, so the watchdog
    /// does not count it; the currents stay what they were.
    pub fn late_period(&self) -> &[f64] {
        &self.applied
    }

    pub fn status(&self) -> DriverStatus {
        self.status
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drivers() -> Drivers {
        Drivers::new(DriverConfig { current_limit: 10.0, watchdog_periods: 2 }, 2)
    }

    #[test]
    fn limits_and_enable() {
        let mut d = drivers();
        assert_eq!(d.period(Some((&[1.0, -2.0], false))), &[0.0, 0.0]);
        assert!(d.status().disabled);
        assert_eq!(d.period(Some((&[1.0, -2.0], true))), &[1.0, -2.0]);
        assert!(!d.status().disabled && !d.status().current_limited);
        assert_eq!(d.period(Some((&[12.0, -30.0], true))), &[10.0, -10.0]);
        assert!(d.status().current_limited);
    }

    #[test]
    fn watchdog_is_armed_by_the_first_enable() {
        let mut d = drivers();
        for _ in 0..5 {
            assert_eq!(d.period(None), &[0.0, 0.0]);
        }
        assert!(!d.status().watchdog_fault && d.status().disabled);
    }

    #[test]
    fn drivers_their_controller_disabled_do_not_trip_when_its_frames_stop() {
        let mut d = drivers();
        d.period(Some((&[3.0, 4.0], true)));
        assert_eq!(d.period(Some((&[3.0, 4.0], false))), &[0.0, 0.0], "the controller's last set");
        for _ in 0..5 {
            assert_eq!(d.period(None), &[0.0, 0.0]);
        }
        assert!(!d.status().watchdog_fault && d.status().disabled && d.status().missed_periods == 0);
    }

    #[test]
    fn watchdog_trips_after_the_set_number_of_periods_and_latches() {
        let mut d = drivers();
        d.period(Some((&[3.0, 4.0], true)));
        // one missed period: hold the last currents; the enable is missing (DBC: disabled)
        assert_eq!(d.period(None), &[3.0, 4.0]);
        assert!(!d.status().watchdog_fault && d.status().disabled);
        // second missed period: zero current and the fault bit
        assert_eq!(d.period(None), &[0.0, 0.0]);
        assert!(d.status().watchdog_fault);
        assert_eq!(d.status().missed_periods, 2);
        // commands coming back do not restart the drives by themselves
        assert_eq!(d.period(Some((&[3.0, 4.0], true))), &[0.0, 0.0]);
        assert!(d.status().watchdog_fault);
        // disable acknowledges, enable drives again
        assert_eq!(d.period(Some((&[3.0, 4.0], false))), &[0.0, 0.0]);
        assert!(!d.status().watchdog_fault);
        assert_eq!(d.period(Some((&[3.0, 4.0], true))), &[3.0, 4.0]);
        assert!(!d.status().disabled);
    }

    #[test]
    fn disabled_reports_an_enable_of_0_or_missing_in_every_period() {
        let mut d = drivers();
        d.period(Some((&[1.0, 1.0], true)));
        assert!(!d.status().disabled);
        for _ in 0..700 {
            d.period(None); // the heartbeat stopped (issue 14: the bit stayed 0 for 688 periods)
            assert!(d.status().disabled);
        }
    }
}
