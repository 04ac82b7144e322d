//! The gateway: one FMU on the bus as one DBC node, cycle by cycle.
//!
//! A [`Node`] puts the parts together: the FMU, the [`Transport`] (bus, receive checks, outgoing
//! frames), the [`Role`] (what the node does besides carrying the mapped signals), the
//! [`Pacing`] (lockstep or real time), the [`CsvLog`] and the [`Summary`]. Cycle k, at
//! t_k = k * period:
//!
//! 1. the pacing waits for the cycle's start ([`Pacing::tick`]), taking frames in meanwhile;
//! 2. it exchanges the frames of the cycle and hands back the set the step runs on
//!    ([`Pacing::before_step`]);
//! 3. the role turns the set into the FMU's inputs ([`Role::apply`]), which are set (a drive's
//!    fault under `--on-drive-fault stop` ends the run here, [`crate::drive_fault`]);
//! 4. the log row of t_k is written, the FMU steps to t_{k+1}, its outputs are read;
//! 5. [`Pacing::after_step`] (real time sends the new outputs here).
//!
//! After the last cycle, the outputs at t_n make the log's last row.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use crate::bus::Bus;
use crate::canopen::port::Port;
use crate::dbc::Database;
use crate::drive_fault::OnDriveFault;
use crate::fmu::Fmu;
use crate::log::CsvLog;
use crate::mapping::{DriverConfig, Resolved, Variable};
use crate::pacing::{self, Mode, Pacing, Start, StopFlag, stopping};
use crate::role::{self, Inputs, Role};
use crate::sensor_loss::SensorLoss;
use crate::stats::Summary;
use crate::transport::{Freshness, Transport};

/// Run settings.
#[derive(Debug, Clone)]
pub struct RunConfig {
    pub mode: Mode,
    /// Control period, s.
    pub period: f64,
    /// Simulated time, s (a whole number of periods).
    pub duration: f64,
    /// Lockstep: longest wait for a cycle's frames before the peer counts as lost.
    pub timeout: Duration,
    pub log: Option<PathBuf>,
    /// FMU outputs to log besides the mapped ones (`*` = all outputs).
    pub record: Vec<String>,
    /// Set (by a signal handler) to end the run early and cleanly: the log is flushed and the
    /// summary says at which cycle.
    pub stop: StopFlag,
    /// Controller: what to do when a drive reports a fault ([`crate::drive_fault`]).
    pub on_drive_fault: OnDriveFault,
    /// Controller, real time: what to do when the robot's sensor frames stop
    /// ([`crate::sensor_loss`]).
    pub sensor_loss: SensorLoss,
    /// Real time: when the clock starts (`None`: the role's default, [`Role::waits_for_peer`]).
    pub start: Option<Start>,
    /// Robot: end the run when the controller's last set comes (`--end-with-controller`).
    pub end_with_peer: bool,
}

/// The FMU's values of one cycle: mapped outputs (tx links), recorded variables, inputs (rx
/// links), and the role's log values.
struct Values {
    outputs: Vec<f64>,
    recorded: Vec<f64>,
    inputs: Inputs,
    role: Vec<f64>,
}

/// One bridge node.
pub struct Node<'a> {
    node: String,
    fmu: Fmu,
    transport: Transport<'a>,
    role: Box<dyn Role>,
    pacing: Box<dyn Pacing>,
    cfg: RunConfig,
    out_vars: Vec<Variable>,
    in_vars: Vec<Variable>,
    record_vars: Vec<Variable>,
}

impl<'a> Node<'a> {
    pub fn new(
        db: &'a Database,
        res: Resolved,
        fmu: Fmu,
        bus: Box<dyn Bus>,
        cfg: RunConfig,
        driver: Option<DriverConfig>,
    ) -> Result<Node<'a>, String> {
        let pacing = pacing::new(cfg.mode, cfg.period, cfg.timeout, cfg.stop, cfg.start);
        let port = Port::new(&res, driver, cfg.on_drive_fault);
        let transport = Transport::new(db, &res, bus, pacing.freshness(), port)?;
        let unplaceable = transport.inbox.unplaceable_senders();
        if pacing.freshness() == Freshness::Realtime && !unplaceable.is_empty() {
            return Err(format!(
                "real-time mode places a sender's frames by the cycle its heartbeat or status frame carries, but the \
                 receive set has no such frame of {} (add it to the mapping, or run in lockstep)",
                unplaceable.join(", ")
            ));
        }
        let mut record_vars = Vec::new();
        for name in &cfg.record {
            if name == "*" {
                record_vars.extend(fmu.outputs());
            } else {
                record_vars.push(fmu.any_variable(name)?.0);
            }
        }
        let role = role::new(&res, driver, cfg.on_drive_fault, cfg.sensor_loss, cfg.end_with_peer)?;
        Ok(Node {
            node: res.node.clone(),
            out_vars: res.tx.iter().map(|l| l.variable.clone()).chain(res.port_outputs()).collect(),
            in_vars: res.rx.iter().map(|l| l.variable.clone()).chain(res.port_inputs()).collect(),
            record_vars,
            fmu,
            transport,
            role,
            pacing,
            cfg,
        })
    }

    fn open_log(&self) -> Result<Option<CsvLog>, String> {
        let Some(p) = &self.cfg.log else { return Ok(None) };
        let mut cols = vec!["time".to_string()];
        for vars in [&self.in_vars, &self.out_vars, &self.record_vars] {
            cols.extend(vars.iter().map(|v| v.name.clone()));
        }
        cols.extend(self.role.log_columns().iter().map(|&c| c.to_owned()));
        CsvLog::create(p, &cols).map(Some)
    }

    /// The FMU's outputs now: the mapped and the recorded ones.
    fn read_outputs(&self, v: &mut Values) -> Result<(), String> {
        self.fmu.get_values(&self.out_vars, &mut v.outputs)?;
        self.fmu.get_values(&self.record_vars, &mut v.recorded)
    }

    /// Set the inputs the role gave a value this cycle.
    fn set_inputs(&self, inputs: &Inputs) -> Result<(), String> {
        if inputs.all_fresh() {
            return self.fmu.set_values(&self.in_vars, &inputs.values);
        }
        let (vars, vals): (Vec<Variable>, Vec<f64>) =
            inputs.fresh().map(|j| (self.in_vars[j].clone(), inputs.values[j])).unzip();
        self.fmu.set_values(&vars, &vals)
    }

    /// Run the whole experiment.
    pub fn run(mut self) -> Result<Summary, String> {
        let h = self.cfg.period;
        let n = (self.cfg.duration / h).round();
        if !(n >= 1.0 && (n * h - self.cfg.duration).abs() <= 1e-9 * self.cfg.duration.max(1.0)) {
            return Err(format!("the duration {} s is not a whole number of periods of {h} s", self.cfg.duration));
        }
        self.fmu.setup_and_initialize(0.0, self.cfg.duration)?;
        let mut log = self.open_log()?;
        let mut v = Values {
            outputs: vec![0.0; self.out_vars.len()],
            recorded: vec![0.0; self.record_vars.len()],
            inputs: Inputs::new(self.in_vars.len()),
            role: Vec::new(),
        };
        self.read_outputs(&mut v)?;
        // the outputs at t = 0 are what the CANopen drives' objects hold at their boot (the
        // master reads the positions by SDO at its start-up)
        self.transport.put_outputs(&v.outputs)?;
        let begin = Instant::now();
        self.transport.start(self.cfg.timeout)?;
        let mut summary = Summary {
            node: self.node.clone(),
            mode: format!("{:?}", self.cfg.mode).to_lowercase(),
            period_s: h,
            ..Summary::default()
        };
        let started = self.pacing.start(&mut self.transport, self.role.as_ref())?;
        let wall0 = started.unwrap_or_else(Instant::now);
        summary.start_wait_s = wall0.saturating_duration_since(begin).as_secs_f64();
        let result = match started {
            Some(_) => self.cycles(n as u64, &mut v, &mut log, &mut summary),
            // stopped by a signal while it waited for its peer: no cycle ran
            None => {
                summary.stopped_early = true;
                Ok(0)
            }
        };
        if let Some(l) = log.as_mut() {
            l.flush()?;
        }
        let last = result?;
        self.pacing.farewell(last, &v.outputs, &mut self.transport, self.role.as_mut())?;
        self.fmu.terminate()?;
        summary.wall_time_s = wall0.elapsed().as_secs_f64();
        self.transport.summarize(&mut summary);
        self.pacing.summarize(&mut summary);
        self.role.summarize(&mut summary);
        Ok(summary)
    }

    /// Cycles 0..n (and the outputs at t_n), logging each. Returns the cycle the run ended in
    /// (n, or where a signal or a policy stopped it).
    fn cycles(&mut self, n: u64, v: &mut Values, log: &mut Option<CsvLog>, s: &mut Summary) -> Result<u64, String> {
        let h = self.cfg.period;
        for k in 0..=n {
            if stopping(self.cfg.stop) {
                s.stopped_early = true;
                return Ok(k);
            }
            self.pacing.tick(k, &mut self.transport)?;
            let t = k as f64 * h;
            if k == n {
                last_row(log, t, v, self.role.as_ref())?;
                return Ok(k);
            }
            let Some(rx) = self.pacing.before_step(k, &v.outputs, &mut self.transport, self.role.as_mut())? else {
                s.stopped_early = true;
                return Ok(k);
            };
            self.role.apply(k, &rx, &mut v.inputs);
            let peer_ended = self.role.peer_ended();
            if peer_ended || self.role.stop_reason().or_else(|| self.transport.stop_reason()).is_some() {
                // the peer's run ended and this one ends with it (--end-with-controller), or a
                // drive's fault under --on-drive-fault stop, or a lost robot under
                // --on-sensor-loss stop: the FMU does not step on it; the log's last row is the
                // outputs at t_k, as at the end of a run (a stop's message is in the summary;
                // the caller ends with it)
                s.ended_with_peer = peer_ended;
                last_row(log, t, v, self.role.as_ref())?;
                return Ok(k);
            }
            self.set_inputs(&v.inputs)?;
            write_row(log, t, v, self.role.as_ref(), self.pacing.flush_row(k))?;
            let t_next = (k + 1) as f64 * h;
            self.fmu.do_step(t, t_next - t)?;
            s.cycles = k + 1;
            self.read_outputs(v)?;
            self.pacing.after_step(k, &v.outputs, &mut self.transport, self.role.as_mut())?;
        }
        Ok(n)
    }
}

/// The run's last log row, at `t`: the outputs there, no inputs.
fn last_row(log: &mut Option<CsvLog>, t: f64, v: &mut Values, role: &dyn Role) -> Result<(), String> {
    v.inputs.clear();
    write_row(log, t, v, role, true)
}

/// The log row of time `t`: inputs, outputs, recorded variables, the role's values.
fn write_row(log: &mut Option<CsvLog>, t: f64, v: &mut Values, role: &dyn Role, flush: bool) -> Result<(), String> {
    let Some(log) = log else { return Ok(()) };
    v.role.clear();
    role.log_values(&mut v.role);
    log.row(&[&[t], &v.inputs.values, &v.outputs, &v.recorded, &v.role], flush)
}
