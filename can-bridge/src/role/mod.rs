//! What a node does with its frames besides carrying the mapped signals: the [`Role`]. The cycle
//! loop ([`crate::node`]) and its pacing ([`crate::pacing`]) call it at fixed points of each
//! cycle; the role knows nothing about the bus or the clock.
//!
//! - [`Gateway`] (`role = "plain"`): the received signals become the FMU's inputs, nothing else.
//! - [`ControllerRole`]: also sends the heartbeat (`cycle`, `enable`, `sensor_cycle`) and reads
//!   the drivers' status.
//! - [`RobotRole`]: the motor drivers ([`crate::driver`]) turn the commands into the plant's
//!   currents; sends the driver status; measures the end-to-end latency (real time).
//!
//! The role signals are named in [`crate::protocol`] only.

mod controller;
mod gateway;
mod robot;

use std::time::{Duration, Instant};

pub use controller::ControllerRole;
pub use gateway::Gateway;
pub use robot::RobotRole;

use crate::drive_fault::OnDriveFault;
use crate::mapping::{DriverConfig, Resolved};
use crate::protocol::RoleKind;
use crate::sensor_loss::SensorLoss;
use crate::stats::Summary;
use crate::transport::{Outbox, RxSet};

/// The FMU inputs of a node, one per rx link of the mapping, and which of them are to be set
/// this cycle.
#[derive(Debug, Clone)]
pub struct Inputs {
    /// The value each input was last given (NaN: never).
    pub values: Vec<f64>,
    fresh: Vec<bool>,
}

impl Inputs {
    pub fn new(n: usize) -> Inputs {
        Inputs { values: vec![f64::NAN; n], fresh: vec![false; n] }
    }

    /// The received values become the inputs; an input whose signal has nothing this cycle
    /// keeps its value (and is not set again).
    pub fn feed(&mut self, rx: &RxSet) {
        self.fresh.fill(false);
        for ((x, f), v) in self.values.iter_mut().zip(&mut self.fresh).zip(&rx.data) {
            if let Some(v) = *v {
                *x = v;
                *f = true;
            }
        }
    }

    /// No input is set this cycle: each keeps its value.
    pub fn hold(&mut self) {
        self.fresh.fill(false);
    }

    /// Every input gets a value from `values`.
    pub fn set_all(&mut self, values: &[f64]) {
        self.values.copy_from_slice(values);
        self.fresh.fill(true);
    }

    /// Is every input to be set this cycle?
    pub fn all_fresh(&self) -> bool {
        self.fresh.iter().all(|&f| f)
    }

    /// The inputs to set this cycle: their indices.
    pub fn fresh(&self) -> impl Iterator<Item = usize> + '_ {
        self.fresh.iter().enumerate().filter(|(_, f)| **f).map(|(j, _)| j)
    }

    /// Forget the values (the log's last row has no inputs).
    pub fn clear(&mut self) {
        self.values.fill(f64::NAN);
        self.fresh.fill(false);
    }
}

/// What a decision about a missing lockstep set looks like to the role.
#[derive(Debug, Clone, Copy)]
pub struct MissingSet<'a> {
    pub cycle: u64,
    /// How long the node waited.
    pub waited: Duration,
    /// The messages that did not come.
    pub messages: &'a [String],
    /// The peer was there in the cycle before (the first of a run of missing sets).
    pub first: bool,
}

/// The protocol behaviour of a node.
pub trait Role {
    /// Fill the role's own signals of cycle `k` into the outgoing messages (after the mapped
    /// outputs). `peer_seen`: a frame of every message of the receive set has been used (in
    /// lockstep a cycle's set is complete by construction, so this is always true there).
    fn fill(&mut self, _k: u64, _peer_seen: bool, _tx: &mut Outbox) {}

    /// The frames of cycle `k` went out at `at`.
    fn sent(&mut self, _k: u64, _at: Instant) {}

    /// Turn the values received for cycle `k` into the FMU's inputs.
    fn apply(&mut self, k: u64, rx: &RxSet, inputs: &mut Inputs);

    /// Lockstep: the set of a cycle did not come in time. `true`: go on without it (the cycle
    /// runs on an incomplete set); `false`: the run fails.
    fn ride_out(&mut self, _missing: &MissingSet) -> bool {
        false
    }

    /// Real time: wait up to half a period after the tick for a set that is late (the other
    /// node's clock is out of phase).
    fn awaits_late_set(&self) -> bool {
        false
    }

    /// Real time: start the run's clock only once a whole set of the peer's frames has come
    /// ([`crate::pacing::Realtime`]), so that the first step runs on the peer's values and not
    /// on the FMU's start values. The controller waits for its robot (the sensors); the robot,
    /// which stands in for drives and sensors that are powered on, does not wait.
    fn waits_for_peer(&self) -> bool {
        false
    }

    /// Columns the role adds to the CSV log.
    fn log_columns(&self) -> &'static [&'static str] {
        &[]
    }

    /// This row's values of [`Role::log_columns`].
    fn log_values(&self, _out: &mut Vec<f64>) {}

    /// The role's figures into the summary (after the pacing's).
    fn summarize(&self, _s: &mut Summary) {}

    /// The run has ended (its last cycle, a policy's stop, or a signal): does the role send one
    /// last set? The controller's says its drives are disabled, so that they go to zero current
    /// without a fault when its frames stop (a controller that dies still trips them).
    fn farewell(&mut self) -> bool {
        false
    }

    /// The peer's run has ended and this one ends with it, at this cycle (the robot under
    /// `--end-with-controller`, once its controller's last set came): a normal end.
    fn peer_ended(&self) -> bool {
        false
    }

    /// Why the run is to end now (a drive's fault under `--on-drive-fault stop`, a lost robot
    /// under `--on-sensor-loss stop`), if it is.
    fn stop_reason(&self) -> Option<&str> {
        None
    }
}

/// The role a resolved mapping asks for (the robot needs its driver settings; the controller
/// answers its drivers' faults by `on_fault` and a lost robot by `sensor_loss`).
pub fn new(
    res: &Resolved,
    driver: Option<DriverConfig>,
    on_fault: OnDriveFault,
    sensor_loss: SensorLoss,
    end_with_controller: bool,
) -> Result<Box<dyn Role>, String> {
    Ok(match (res.role, driver) {
        (RoleKind::Plain, _) => Box::new(Gateway),
        (RoleKind::Controller, _) => Box::new(ControllerRole::new(res, on_fault, sensor_loss)?),
        (RoleKind::Robot, Some(d)) => Box::new(RobotRole::new(res, d, end_with_controller)?),
        (RoleKind::Robot, None) => return Err("role robot needs driver settings".into()),
    })
}

/// A role signal of the resolved mapping that the role cannot do without.
fn needed<T>(found: Option<T>, res: &Resolved, name: &str) -> Result<T, String> {
    found.ok_or_else(|| format!("role {} needs signal '{name}' (not in the resolved mapping)", res.role.name()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_keep_what_did_not_come() {
        let mut i = Inputs::new(3);
        let rx = |data: Vec<Option<f64>>| RxSet {
            slots: vec![],
            data,
            valid: true,
            synchronous: true,
            newest_arrival: None,
            late: false,
            drives: None,
        };
        i.feed(&rx(vec![Some(1.0), None, Some(3.0)]));
        assert_eq!(i.fresh().collect::<Vec<_>>(), [0, 2]);
        i.feed(&rx(vec![None, Some(2.0), Some(4.0)]));
        assert_eq!(i.fresh().collect::<Vec<_>>(), [1, 2]);
        assert_eq!(i.values, [1.0, 2.0, 4.0]);
        i.set_all(&[5.0, 6.0, 7.0]);
        assert!(i.all_fresh() && i.fresh().count() == 3);
        i.clear();
        assert!(i.values.iter().all(|x| x.is_nan()) && i.fresh().count() == 0);
    }
}
