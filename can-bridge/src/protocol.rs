//! The role protocol between the controller and the robot: the kinds of role a bridge node can
//! play and the signals each one fills and reads itself (heartbeat and driver status), by their
//! DBC names. This table is the one place those names are written; the mapping check
//! ([`crate::mapping::Resolved`]) and the roles ([`crate::role`]) both read it. Where the signals
//! sit in the frames is the DBC's business.

use serde::Deserialize;

/// Heartbeat (controller -> robot): the controller's cycle k.
pub const CYCLE: &str = "cycle";
/// Heartbeat: the drivers may apply current.
pub const ENABLE: &str = "enable";
/// Heartbeat: 1 in the controller's last set, sent when its run ends (enable is 0 with it).
pub const RUN_ENDS: &str = "run_ends";
/// Heartbeat: low 16 bits of the `robot_cycle` of the sensor set the commands were computed
/// from ([`NO_SENSOR_CYCLE`]: none yet).
pub const SENSOR_CYCLE: &str = "sensor_cycle";
/// Driver status (robot -> controller): the robot's cycle k.
pub const ROBOT_CYCLE: &str = "robot_cycle";
/// Driver status: the watchdog fault is latched (currents forced to zero).
pub const WATCHDOG_FAULT: &str = "watchdog_fault";
/// Driver status: the drivers are disabled.
pub const DISABLED: &str = "disabled";
/// Driver status: a command was limited this period.
pub const CURRENT_LIMITED: &str = "current_limited";
/// Driver status: consecutive periods without a valid command set (saturates at 255).
pub const MISSED_PERIODS: &str = "missed_periods";

/// The signals that carry their sender's cycle in full: a frame of them is its own freshness
/// reference ([`crate::e2e`]).
pub const CARRIES_CYCLE: [&str; 2] = [CYCLE, ROBOT_CYCLE];

/// [`SENSOR_CYCLE`] before any sensor set has been used.
pub const NO_SENSOR_CYCLE: f64 = 65535.0;

/// Protocol behaviour of a bridge node (the mapping file's `role`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RoleKind {
    /// Signals only.
    Plain,
    /// Sends `cycle`, `enable` and `sensor_cycle` (heartbeat / sync).
    Controller,
    /// Motor drivers: limits, enable and watchdog on the received commands; sends the status.
    Robot,
}

/// A signal a role fills or reads itself. A required one must be in the layout's messages of
/// the right direction; an optional one is used when it is there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RoleSignal {
    pub name: &'static str,
    pub required: bool,
}

const fn required(name: &'static str) -> RoleSignal {
    RoleSignal { name, required: true }
}

const fn optional(name: &'static str) -> RoleSignal {
    RoleSignal { name, required: false }
}

const CONTROLLER_SENDS: &[RoleSignal] =
    &[required(CYCLE), required(ENABLE), required(SENSOR_CYCLE), optional(RUN_ENDS)];
const CONTROLLER_READS: &[RoleSignal] = &[optional(ROBOT_CYCLE), optional(WATCHDOG_FAULT)];
const ROBOT_SENDS: &[RoleSignal] = &[
    required(ROBOT_CYCLE),
    required(WATCHDOG_FAULT),
    optional(DISABLED),
    optional(CURRENT_LIMITED),
    optional(MISSED_PERIODS),
];
const ROBOT_READS: &[RoleSignal] = &[required(CYCLE), required(ENABLE), optional(SENSOR_CYCLE), optional(RUN_ENDS)];
/// With CANopen drives the heartbeat and the driver status are the drives' (NMT, SYNC,
/// controlword, statusword): the DBC side keeps only the robot's cycle, the sensor frames'
/// freshness reference.
const CANOPEN_CONTROLLER_READS: &[RoleSignal] = &[optional(ROBOT_CYCLE)];
const CANOPEN_ROBOT_SENDS: &[RoleSignal] = &[required(ROBOT_CYCLE)];

impl RoleKind {
    /// The transmitted signals the role fills itself (`canopen`: beside CANopen drives).
    pub fn sends(self, canopen: bool) -> &'static [RoleSignal] {
        match (self, canopen) {
            (RoleKind::Plain, _) | (RoleKind::Controller, true) => &[],
            (RoleKind::Controller, false) => CONTROLLER_SENDS,
            (RoleKind::Robot, false) => ROBOT_SENDS,
            (RoleKind::Robot, true) => CANOPEN_ROBOT_SENDS,
        }
    }

    /// The received signals the role reads.
    pub fn reads(self, canopen: bool) -> &'static [RoleSignal] {
        match (self, canopen) {
            (RoleKind::Plain, _) | (RoleKind::Robot, true) => &[],
            (RoleKind::Controller, false) => CONTROLLER_READS,
            (RoleKind::Controller, true) => CANOPEN_CONTROLLER_READS,
            (RoleKind::Robot, false) => ROBOT_READS,
        }
    }

    /// The name of the role as the mapping file writes it.
    pub fn name(self) -> &'static str {
        match self {
            RoleKind::Plain => "plain",
            RoleKind::Controller => "controller",
            RoleKind::Robot => "robot",
        }
    }

    /// Who sends the signals the role reads.
    pub fn peer(self) -> &'static str {
        match self {
            RoleKind::Plain => "other nodes",
            RoleKind::Controller => "robot",
            RoleKind::Robot => "controller",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn what_one_role_sends_the_other_reads() {
        let names = |l: &[RoleSignal]| l.iter().map(|s| s.name).collect::<Vec<_>>();
        for canopen in [false, true] {
            assert_eq!(names(RoleKind::Controller.sends(canopen)), names(RoleKind::Robot.reads(canopen)));
            let status = names(RoleKind::Robot.sends(canopen));
            assert!(names(RoleKind::Controller.reads(canopen)).iter().all(|n| status.contains(n)));
        }
    }

    #[test]
    fn every_role_signal_is_in_the_shipped_dbc() {
        use crate::dbc::{Database, Layout};
        let db = Database::hexapod();
        for layout in [Layout::Classic, Layout::Fd, Layout::CanOpen] {
            let msgs = db.layout(layout);
            let canopen = layout == Layout::CanOpen;
            for kind in [RoleKind::Plain, RoleKind::Controller, RoleKind::Robot] {
                for s in kind.sends(canopen).iter().chain(kind.reads(canopen)) {
                    assert!(db.find_signal(&msgs, s.name).is_ok(), "{layout}: {}", s.name);
                }
            }
        }
    }
}
