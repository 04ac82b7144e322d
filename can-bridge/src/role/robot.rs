//! The robot's role: the 18 motor drivers between the command frames and the plant, the driver
//! status they send, the heartbeat checks, and the end-to-end latency (real time: from sending a
//! sensor set to receiving the commands computed from it). With CANopen drives the transport's
//! port runs the drives; the role applies their currents and logs their status.

use std::collections::HashMap;
use std::time::Instant;

use super::{Inputs, MissingSet, Role, needed};
use crate::driver::{DriverStatus, Drivers};
use crate::mapping::{DriverConfig, Resolved};
use crate::protocol::{self, NO_SENSOR_CYCLE};
use crate::stats::{Samples, Summary};
use crate::transport::{Outbox, RxSet, RxSignal, TxSignal};

/// The driver status columns of the log, in [`status_values`] order.
const LOG_COLUMNS: [&str; 4] =
    ["driver.watchdog_fault", "driver.disabled", "driver.current_limited", "driver.missed_periods"];

fn status_values(s: DriverStatus) -> [f64; 4] {
    [
        f64::from(u8::from(s.watchdog_fault)),
        f64::from(u8::from(s.disabled)),
        f64::from(u8::from(s.current_limited)),
        f64::from(s.missed_periods),
    ]
}

/// Where the status signals go (all optional in a layout).
struct StatusSignals {
    watchdog_fault: TxSignal,
    disabled: Option<TxSignal>,
    current_limited: Option<TxSignal>,
    missed_periods: Option<TxSignal>,
}

/// Where the motor drivers are.
enum DriverSide {
    /// The DBC protocol: the heartbeat and the commands come as DBC signals, the drivers'
    /// logic ([`Drivers`]) is here, the status goes out as DBC signals.
    Dbc { drivers: Drivers, status: StatusSignals, cycle: RxSignal, enable: RxSignal, sensor_cycle: Option<RxSignal> },
    /// CANopen drives (`--drives canopen`): the transport's port runs them; the role takes the
    /// currents they apply and their status.
    CanOpen { status: DriverStatus },
}

pub struct RobotRole {
    side: DriverSide,
    robot_cycle: TxSignal,
    /// Send time of each sensor set by its cycle's low 16 bits.
    sensor_sent: HashMap<u16, Instant>,
    latencies: Samples,
    cycle_mismatches: u64,
    watchdog_fault_periods: u64,
    first_watchdog_fault_cycle: Option<u64>,
    current_limited_periods: u64,
    /// Commands of this cycle, one per rx link (kept to save allocating each cycle).
    commands: Vec<f64>,
    /// `--end-with-controller`: the run ends when the controller's last set comes (DBC: its
    /// heartbeat's `run_ends`; CANopen: every drive NMT stopped), at that cycle.
    end_with_controller: bool,
    run_ends: Option<RxSignal>,
    controller_ended_at: Option<u64>,
}

impl RobotRole {
    pub fn new(res: &Resolved, driver: DriverConfig, end_with_controller: bool) -> Result<RobotRole, String> {
        let tx = |name| needed(TxSignal::role(res, name), res, name);
        let rx = |name| needed(RxSignal::role(res, name), res, name);
        let side = if res.drives.is_some() {
            DriverSide::CanOpen { status: DriverStatus { disabled: true, ..DriverStatus::default() } }
        } else {
            DriverSide::Dbc {
                drivers: Drivers::new(driver, res.rx.len()),
                status: StatusSignals {
                    watchdog_fault: tx(protocol::WATCHDOG_FAULT)?,
                    disabled: TxSignal::role(res, protocol::DISABLED),
                    current_limited: TxSignal::role(res, protocol::CURRENT_LIMITED),
                    missed_periods: TxSignal::role(res, protocol::MISSED_PERIODS),
                },
                cycle: rx(protocol::CYCLE)?,
                enable: rx(protocol::ENABLE)?,
                sensor_cycle: RxSignal::role(res, protocol::SENSOR_CYCLE),
            }
        };
        let run_ends = RxSignal::role(res, protocol::RUN_ENDS);
        if end_with_controller && res.drives.is_none() && run_ends.is_none() {
            return Err(format!(
                "--end-with-controller needs the heartbeat's '{}' signal, which {} does not map",
                protocol::RUN_ENDS,
                res.node
            ));
        }
        Ok(RobotRole {
            side,
            robot_cycle: tx(protocol::ROBOT_CYCLE)?,
            sensor_sent: HashMap::new(),
            latencies: Samples::default(),
            cycle_mismatches: 0,
            watchdog_fault_periods: 0,
            first_watchdog_fault_cycle: None,
            current_limited_periods: 0,
            commands: vec![0.0; res.rx.len() + res.port_inputs().len()],
            end_with_controller,
            run_ends,
            controller_ended_at: None,
        })
    }

    /// The drivers' status this period.
    fn status(&self) -> DriverStatus {
        match &self.side {
            DriverSide::Dbc { drivers, .. } => drivers.status(),
            DriverSide::CanOpen { status } => *status,
        }
    }

    /// Real time: the latency of the command set `rx` (arrival of its newest frame minus the
    /// send time of the sensor set it was computed from).
    fn measure_latency(&mut self, rx: &RxSet, sensor_cycle: Option<RxSignal>) {
        if let Some(sc) = sensor_cycle.and_then(|at| rx.get(at))
            && sc < NO_SENSOR_CYCLE
            && let Some(sent) = self.sensor_sent.get(&(sc as u16))
        {
            let arrival = rx.newest_arrival.unwrap_or_else(Instant::now);
            self.latencies.push(arrival.saturating_duration_since(*sent).as_secs_f64());
        }
    }

    /// The DBC protocol's drivers: one period on the received set; their currents become the
    /// plant's inputs.
    fn dbc_period(&mut self, k: u64, rx: &RxSet, inputs: &mut Inputs) {
        let DriverSide::Dbc { cycle, enable, sensor_cycle, .. } = &self.side else { unreachable!("DBC side") };
        let (cycle, enable, sensor_cycle) = (*cycle, *enable, *sensor_cycle);
        // Lockstep: a command set whose heartbeat names another cycle is not this cycle's: the
        // drivers treat it as missing (their watchdog counts the period), never apply it late.
        let mut valid = rx.valid;
        if rx.valid {
            if rx.synchronous {
                if rx.get(cycle).is_some_and(|c| c as u64 != (k & 0xFFFF_FFFF)) {
                    self.cycle_mismatches += 1;
                    valid = false;
                }
            } else {
                self.measure_latency(rx, sensor_cycle);
            }
        }
        let enable = rx.get(enable).is_some_and(|e| e != 0.0);
        if valid && self.run_ends.and_then(|at| rx.get(at)).is_some_and(|e| e != 0.0) {
            self.controller_ended_at.get_or_insert(k);
        }
        for (c, v) in self.commands.iter_mut().zip(&rx.data) {
            *c = v.unwrap_or(0.0);
        }
        let DriverSide::Dbc { drivers, .. } = &mut self.side else { unreachable!("DBC side") };
        inputs.set_all(match (valid, rx.late) {
            (true, _) => drivers.period(Some((&self.commands, enable))),
            (false, true) => drivers.late_period(),
            (false, false) => drivers.period(None),
        });
    }
}

impl Role for RobotRole {
    fn fill(&mut self, k: u64, _peer_seen: bool, tx: &mut Outbox) {
        tx.set(self.robot_cycle, (k & 0xFFFF_FFFF) as f64);
        let DriverSide::Dbc { drivers, status: st, .. } = &self.side else { return };
        let s = drivers.status();
        tx.set(st.watchdog_fault, f64::from(u8::from(s.watchdog_fault)));
        for (at, v) in [
            (st.disabled, f64::from(u8::from(s.disabled))),
            (st.current_limited, f64::from(u8::from(s.current_limited))),
            (st.missed_periods, f64::from(s.missed_periods.min(255))),
        ] {
            if let Some(at) = at {
                tx.set(at, v);
            }
        }
    }

    fn sent(&mut self, k: u64, at: Instant) {
        let c = (k & 0xFFFF) as u16;
        self.sensor_sent.insert(c, at);
        if self.sensor_sent.len() > 4096 {
            self.sensor_sent.retain(|&old, _| c.wrapping_sub(old) < 1024);
        }
    }

    fn apply(&mut self, k: u64, rx: &RxSet, inputs: &mut Inputs) {
        match &mut self.side {
            DriverSide::Dbc { .. } => self.dbc_period(k, rx, inputs),
            DriverSide::CanOpen { status } => {
                // the drives ran at the SYNC (or counted a period without one): their currents
                if let Some(d) = rx.drives {
                    *status = DriverStatus {
                        watchdog_fault: d.fault,
                        disabled: d.disabled,
                        current_limited: d.limited,
                        missed_periods: d.missed_periods,
                    };
                    if d.stopped {
                        self.controller_ended_at.get_or_insert(k);
                    }
                }
                for (c, v) in self.commands.iter_mut().zip(&rx.data) {
                    *c = v.unwrap_or(0.0);
                }
                inputs.set_all(&self.commands);
            }
        }
        let status = self.status();
        if status.watchdog_fault {
            self.watchdog_fault_periods += 1;
            self.first_watchdog_fault_cycle.get_or_insert(k);
        }
        if status.current_limited {
            self.current_limited_periods += 1;
        }
    }

    fn ride_out(&mut self, m: &MissingSet) -> bool {
        if m.first {
            eprintln!(
                "can-bridge: cycle {}: no complete command set within {:.3} s (missing {}): the drivers count a missed period",
                m.cycle,
                m.waited.as_secs_f64(),
                m.messages.join(", ")
            );
        }
        true
    }

    fn awaits_late_set(&self) -> bool {
        true
    }

    fn peer_ended(&self) -> bool {
        self.end_with_controller && self.controller_ended_at.is_some()
    }

    fn log_columns(&self) -> &'static [&'static str] {
        &LOG_COLUMNS
    }

    fn log_values(&self, out: &mut Vec<f64>) {
        out.extend(status_values(self.status()));
    }

    fn summarize(&self, s: &mut Summary) {
        s.cycle_mismatches = self.cycle_mismatches;
        s.watchdog_fault_periods = self.watchdog_fault_periods;
        s.first_watchdog_fault_cycle = self.first_watchdog_fault_cycle;
        s.current_limited_periods = self.current_limited_periods;
        s.controller_ended_at = self.controller_ended_at;
        if let Some(t) = &mut s.timing {
            let l = self.latencies.spread();
            t.latency_samples = self.latencies.len() as u64;
            (t.latency_mean_s, t.latency_p99_s, t.latency_max_s) = (l.mean, l.p99, l.max);
        }
    }
}
