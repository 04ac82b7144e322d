//! The controller's role: the heartbeat and sync signals, and the drivers' status read back,
//! with the answer to a latched watchdog fault (`--on-drive-fault`, [`crate::drive_fault`]: the
//! acknowledgement is a command set with `enable` = 0). Beside CANopen drives the transport's
//! port is their master (and watches their faults); the role checks the robot's cycle of the
//! sensor frames as it does with the DBC protocol, and in real time answers a robot whose sensor
//! frames stop (`--on-sensor-loss`, [`crate::sensor_loss`]).

use super::{Inputs, Role, needed};
use crate::drive_fault::{FaultWatch, OnDriveFault};
use crate::mapping::Resolved;
use crate::protocol::{self, NO_SENSOR_CYCLE};
use crate::sensor_loss::{HeldWatch, SensorLoss};
use crate::stats::Summary;
use crate::transport::{Outbox, RxSet, RxSignal, TxSignal};

/// The heartbeat's signals (none beside CANopen drives: the master's NMT, SYNC and controlword
/// do their work).
struct Heartbeat {
    cycle: TxSignal,
    enable: TxSignal,
    sensor_cycle: TxSignal,
    /// The last set says the run ends (when the layout has the signal).
    run_ends: Option<TxSignal>,
}

pub struct ControllerRole {
    heartbeat: Option<Heartbeat>,
    robot_cycle: Option<RxSignal>,
    watchdog_fault: Option<RxSignal>,
    /// `robot_cycle` of the last sensor set used.
    last_sensor_cycle: Option<u64>,
    /// Status frames that reported a watchdog fault.
    drivers_reported_fault: u64,
    /// The DBC protocol's drivers (one status for all of them); none beside CANopen drives.
    faults: Option<FaultWatch>,
    /// Lockstep: sensor sets whose `robot_cycle` was not the controller's cycle.
    cycle_mismatches: u64,
    /// Real time: the cycles since the first complete sensor set that ran on held values (the
    /// robot's frames of the period did not all come), and the answer to a run of them.
    held: HeldWatch,
    /// The run has ended: the last heartbeat disables the drivers.
    ending: bool,
}

impl ControllerRole {
    pub fn new(res: &Resolved, on_fault: OnDriveFault, sensor_loss: SensorLoss) -> Result<ControllerRole, String> {
        let tx = |name| needed(TxSignal::role(res, name), res, name);
        let heartbeat = match res.drives {
            Some(_) => None,
            None => Some(Heartbeat {
                cycle: tx(protocol::CYCLE)?,
                enable: tx(protocol::ENABLE)?,
                sensor_cycle: tx(protocol::SENSOR_CYCLE)?,
                run_ends: TxSignal::role(res, protocol::RUN_ENDS),
            }),
        };
        let watchdog_fault = RxSignal::role(res, protocol::WATCHDOG_FAULT);
        let faults = (heartbeat.is_some() && watchdog_fault.is_some())
            .then(|| FaultWatch::new(on_fault, vec!["the motor drivers".into()]));
        Ok(ControllerRole {
            heartbeat,
            robot_cycle: RxSignal::role(res, protocol::ROBOT_CYCLE),
            watchdog_fault,
            last_sensor_cycle: None,
            drivers_reported_fault: 0,
            faults,
            cycle_mismatches: 0,
            held: HeldWatch::new(sensor_loss),
            ending: false,
        })
    }
}

impl Role for ControllerRole {
    fn fill(&mut self, k: u64, peer_seen: bool, tx: &mut Outbox) {
        let Some(h) = &self.heartbeat else { return };
        tx.set(h.cycle, (k & 0xFFFF_FFFF) as f64);
        // enable the drivers only once every sensor message has been received, and not while
        // their latched fault is being acknowledged (the last set, at the end, acknowledges
        // nothing: it disables them)
        let acknowledging = !self.ending
            && self.faults.as_mut().is_some_and(|w| {
                w.acknowledge(k, 0);
                w.recovering(0)
            });
        tx.set(h.enable, f64::from(u8::from(peer_seen && !acknowledging && !self.ending)));
        tx.set(h.sensor_cycle, self.last_sensor_cycle.map_or(NO_SENSOR_CYCLE, |c| (c & 0xFFFF) as f64));
        if let Some(at) = h.run_ends {
            tx.set(at, f64::from(u8::from(self.ending)));
        }
    }

    fn apply(&mut self, k: u64, rx: &RxSet, inputs: &mut Inputs) {
        let robot_cycle = self.robot_cycle.and_then(|at| rx.get(at));
        // Lockstep: a sensor set whose status names another cycle is not this cycle's: it is
        // not used (the inputs keep their values), as the robot treats such a command set.
        if rx.synchronous && robot_cycle.is_some_and(|c| c as u64 != (k & 0xFFFF_FFFF)) {
            self.cycle_mismatches += 1;
            inputs.hold();
            return;
        }
        if let Some(rc) = robot_cycle {
            self.last_sensor_cycle = Some(rc as u64);
        }
        if !rx.synchronous {
            self.held.cycle(k, rx.valid, rx.late);
        }
        let fault = self.watchdog_fault.and_then(|at| rx.get(at));
        if fault.is_some_and(|f| f != 0.0) {
            self.drivers_reported_fault += 1;
        }
        if let (Some(w), Some(f)) = (&mut self.faults, fault) {
            w.report(k, 0, f != 0.0, || "watchdog_fault in the driver status".into());
        }
        inputs.feed(rx);
    }

    fn waits_for_peer(&self) -> bool {
        true
    }

    fn farewell(&mut self) -> bool {
        self.ending = true;
        true
    }

    fn stop_reason(&self) -> Option<&str> {
        self.faults.as_ref().and_then(FaultWatch::stop).or_else(|| self.held.stop())
    }

    fn summarize(&self, s: &mut Summary) {
        s.drivers_reported_fault = self.drivers_reported_fault;
        if let Some(w) = &self.faults {
            s.drive_faults = Some(w.stats().clone());
        }
        s.cycle_mismatches = self.cycle_mismatches;
        s.held_sensor_cycles = self.held.stats().cloned();
    }
}
