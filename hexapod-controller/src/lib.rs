//! HexapodController: the paper's controller as an FMI model.
//!
//! Mode 1 runs the tripod gait of Sec. 3 and the PD joint control of Eq. (22); mode 2 adds the
//! posture LQI (Sec. 4.1, 4.3: thigh currents i_ai2 of the support legs); mode 3 adds the
//! walking-directional LQI and its reference corrections (Sec. 4.2, 4.3, Fig. 13).
//! On a bump (Sec. 5.2) the height reference rises while the CoG is over it, and a swing leg
//! whose foot force exceeds a threshold stops its downward motion.
//!
//! Timing: the controller samples its inputs every `control.period` seconds, at the sample
//! times t_start + k·control.period of an absolute grid ([`fmi2_export::grid`]) that fall in a
//! communication step [t, t + h), using the inputs set for that step.
//! The currents computed from the sample at t are the outputs after the step, so a master
//! that exchanges values between steps applies them during [t + h, t + 2h): a one-period
//! computation delay, as on the robot's digital controller.

pub mod design;
pub mod feedback;
pub mod io;
pub mod lqr;
pub mod params;
pub mod pd;
pub mod rate;

use fmi2_export::{
    DefaultExperiment, Dependencies, Environment, Grid, Log, Model, ModelError, ModelInfo, ModelResult, VariableTable,
    Variables,
};
use hexapod_model::gait::Gait;
use hexapod_model::params::{JOINTS, LEGS};

use feedback::{Feedback, References};
pub use io::{Inputs, Outputs};
pub use params::{BumpMap, ControllerParams, DesignParams, Mode};
use rate::RateEstimator;

/// Where the measured CoG is with respect to the bump on the map (Sec. 5.2), latched: it
/// moves on only forward, so a CoG that sways back and forth across an edge does not switch
/// the height reference on and off.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum BumpPhase {
    #[default]
    Before,
    Over,
    After,
}

impl BumpMap {
    /// The phase after a sample of the measured CoG y (m), from the phase before it.
    fn phase(&self, before: BumpPhase, y: f64) -> BumpPhase {
        if !self.enabled {
            return BumpPhase::Before;
        }
        match before {
            BumpPhase::Before if y >= self.start_y => BumpPhase::Over,
            BumpPhase::Over if y >= self.start_y + self.length => BumpPhase::After,
            phase => phase,
        }
    }
}

/// The controller model: its inputs, outputs and parameters declare its FMI variables (in
/// this order of value references).
#[derive(Clone, serde::Serialize, serde::Deserialize, Variables)]
pub struct Controller {
    #[fmi(flatten)]
    pub inputs: Inputs,
    #[fmi(flatten)]
    pub out: Outputs,
    #[fmi(flatten)]
    pub params: ControllerParams,
    gait: Option<Gait>,
    feedback: Option<Feedback>,
    rates: RateEstimator<{ LEGS * JOINTS }>,
    /// Per leg: the sole height the current or last support stands on (world z, m), and
    /// the height at which a swing was stopped by ground contact.
    foothold_z: [f64; LEGS],
    stopped_z: [Option<f64>; LEGS],
    /// Whether the leg has touched down since its last lift-off.
    landed: [bool; LEGS],
    was_swinging: [bool; LEGS],
    /// Reference corrections of Fig. 13 (rotating, shank), rad, held per leg; a swinging
    /// leg's corrections fade out over its swing.
    correction: [[f64; 2]; LEGS],
    correction_at_liftoff: [[f64; 2]; LEGS],
    /// Whether inverse kinematics had to clamp a target (reported once).
    ik_clamp_reported: bool,
    /// The sample instants t_start + k·control.period (from initialisation on).
    samples: Option<Grid>,
    /// Where the measured CoG is with respect to the bump.
    bump_phase: BumpPhase,
}

impl Controller {
    fn with_params(params: ControllerParams) -> Self {
        Self {
            params,
            inputs: Inputs::default(),
            out: Outputs::default(),
            gait: None,
            feedback: None,
            rates: RateEstimator::default(),
            foothold_z: [0.0; LEGS],
            stopped_z: [None; LEGS],
            landed: [true; LEGS],
            was_swinging: [false; LEGS],
            correction: [[0.0; 2]; LEGS],
            correction_at_liftoff: [[0.0; 2]; LEGS],
            ik_clamp_reported: false,
            samples: None,
            bump_phase: BumpPhase::Before,
        }
    }

    /// The designs the controller runs with (after initialisation).
    pub fn designs(&self) -> Option<&design::Designs> {
        self.feedback.as_ref().map(|f| f.designs())
    }

    /// One control sample at time t (s), from the current inputs.
    fn sample(&mut self, t: f64, log: &mut Log) {
        let Some(gait) = self.gait.as_ref() else { return };
        let p = &self.params;
        let mut state = gait.state(t);
        // Sec. 5.2: the height reference rises "when the position of the CoG of the body is the
        // same as that of the bump": the measured CoG (laser range finder), latched.
        self.bump_phase = p.bump.phase(self.bump_phase, self.inputs.y);
        let offset = if self.bump_phase == BumpPhase::Over { p.bump_height_offset } else { 0.0 };
        state.body.z += offset;
        // Swing legs stop moving down on contact; support legs stand where they landed. The
        // joints lag their references, so a foot may touch down only after its swing has
        // ended: contact is watched from the second half of the swing until it happens.
        for leg in 0..LEGS {
            if state.swinging[leg] && !self.was_swinging[leg] {
                self.landed[leg] = false;
            }
            let planned = if state.swinging[leg] {
                let s = state.swing_progress[leg];
                self.foothold_z[leg] * (1.0 - p.gait.swing.travel(s)) + p.gait.swing_height * p.gait.swing.lift(s)
            } else {
                if self.was_swinging[leg] {
                    self.foothold_z[leg] = self.stopped_z[leg].take().unwrap_or(0.0);
                }
                self.foothold_z[leg]
            };
            let watching = !self.landed[leg] && (!state.swinging[leg] || state.swing_progress[leg] > 0.5);
            if watching && self.inputs.foot_force[leg] > p.touchdown_force {
                self.landed[leg] = true;
                // Where the sole is now in the world: the encoders' forward kinematics from the
                // measured body pose. A contact within the dead band of the planned ground
                // counts as the ground.
                let i = &self.inputs;
                let measured =
                    hexapod_model::BodyPose { x: i.x, y: i.y, z: i.height, yaw: i.yaw, pitch: i.pitch, roll: i.roll };
                let sole = hexapod_model::kinematics::foot_position(leg, &p.geometry, &i.angle[leg]);
                let z = (measured.position() + measured.rotation() * sole).z;
                let z = if z > TOUCHDOWN_DEAD_BAND { z } else { 0.0 };
                if state.swinging[leg] {
                    self.stopped_z[leg] = Some(z);
                } else {
                    self.foothold_z[leg] = z;
                }
            }
            state.feet_world[leg].z = match (state.swinging[leg], self.stopped_z[leg]) {
                (true, Some(z)) => z,
                _ => planned,
            };
        }
        let (mut q_ref, clamped) = gait.joint_references_for(&state.body, &state.feet_world);
        if clamped && !self.ik_clamp_reported {
            log.warning(format!("t = {t} s: a sole target was out of reach; the leg stretches towards it"));
            self.ik_clamp_reported = true;
        }
        // Reference rates: central difference of the planned reference over one period.
        let half = 0.5 * p.period;
        let lifted = |t: f64| {
            let mut st = gait.state(t);
            st.body.z += offset;
            gait.joint_references_for(&st.body, &st.feet_world).0
        };
        let (q_ahead, q_behind) = (lifted(t + half), lifted((t - half).max(0.0)));
        let span = if t - half < 0.0 { t + half } else { p.period };
        let angles: [f64; LEGS * JOINTS] = std::array::from_fn(|k| self.inputs.angle[k / JOINTS][k % JOINTS]);
        let flat = self.rates.update(&angles, p.period, p.rate_filter);
        let rate_est: [[f64; JOINTS]; LEGS] = std::array::from_fn(|l| std::array::from_fn(|j| flat[l * JOINTS + j]));

        // Feedback of modes 2 and 3 for the support set.
        let set = state.support_set;
        let mode = p.mode;
        let (ahead, behind) = (gait.body_reference(t + half), gait.body_reference((t - half).max(0.0)));
        let thigh_rate = |leg: usize| if span > 0.0 { (q_ahead[leg][1] - q_behind[leg][1]) / span } else { 0.0 };
        let refs = References {
            thigh: std::array::from_fn(|leg| q_ref[leg][1]),
            thigh_rate: std::array::from_fn(thigh_rate),
            posture: [state.body.z - p.geometry.nominal_height(), state.body.pitch, state.body.roll],
            walking: [state.body.x, state.body.y, state.body.yaw],
            walking_rates: [(ahead.x - behind.x) / span, (ahead.y - behind.y) / span, (ahead.yaw - behind.yaw) / span],
        };
        let cmd = match (mode, self.feedback.as_mut()) {
            (Mode::Pd, _) | (_, None) => feedback::Command::default(),
            (m, Some(fb)) => fb.update(set, m == Mode::SixDof, &self.inputs, &rate_est, &refs, p.period, p.rate_filter),
        };
        for leg in 0..LEGS {
            let support = hexapod_model::gait::tripod_of(leg) == set && !state.swinging[leg];
            if support {
                self.correction[leg] = [cmd.rotating_correction[leg], cmd.shank_correction[leg]];
            } else if state.swinging[leg] {
                if !self.was_swinging[leg] {
                    self.correction_at_liftoff[leg] = self.correction[leg];
                }
                let fade = 1.0 - self.params.gait.swing.travel(state.swing_progress[leg]);
                self.correction[leg] = self.correction_at_liftoff[leg].map(|c| c * fade);
            }
            q_ref[leg][0] += self.correction[leg][0];
            q_ref[leg][2] += self.correction[leg][1];
            self.was_swinging[leg] = state.swinging[leg];
        }

        let o = &mut self.out;
        for leg in 0..LEGS {
            for j in 0..JOINTS {
                let rate_ref = if span > 0.0 { (q_ahead[leg][j] - q_behind[leg][j]) / span } else { 0.0 };
                let mut u =
                    p.pd.current(leg, j, q_ref[leg][j] - self.inputs.angle[leg][j], rate_ref - rate_est[leg][j]);
                if j == 1 {
                    u += cmd.posture_current[leg] + cmd.interference_current[leg];
                }
                o.current[leg][j] = u.clamp(-p.current_limit, p.current_limit);
                o.angle_ref[leg][j] = q_ref[leg][j];
                o.rate_estimate[leg][j] = rate_est[leg][j];
            }
            o.swinging[leg] = state.swinging[leg];
            o.fb_torque[leg] = cmd.torque[leg];
            o.fb_current[leg] = cmd.posture_current[leg];
            o.fb_force[leg] = cmd.force[leg];
        }
        o.ref_x = state.body.x;
        o.ref_y = state.body.y;
        o.ref_height = state.body.z;
        o.ref_yaw = state.body.yaw;
        o.ref_pitch = state.body.pitch;
        o.ref_roll = state.body.roll;
        o.phase = state.phase;
        o.support_set = set as i32 + 1;
    }
}

/// A touchdown less than this above the planned ground (m) is taken to be on the ground.
const TOUCHDOWN_DEAD_BAND: f64 = 0.01;

impl Model for Controller {
    fn info() -> ModelInfo {
        ModelInfo {
            model_name: "HexapodController",
            model_identifier: "HexapodController",
            description: "Controller of the six-legged robot: tripod gait (Sec. 3), PD joint control (Eq. 22); posture and walking-directional LQI (Sec. 4) in later modes",
            author: "hexapod-fmu developers",
            version: env!("CARGO_PKG_VERSION"),
            copyright: "hexapod-fmu developers",
            license: "Apache-2.0",
            generation_tool: concat!("fmi2-export ", env!("CARGO_PKG_VERSION")),
            default_experiment: Some(DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 0.01 }),
            variable_step_size: true,
            dependencies: Dependencies::NONE,
        }
    }

    fn variables() -> VariableTable<Self> {
        VariableTable::declared()
    }

    fn new(_env: &Environment) -> ModelResult<Self> {
        Ok(Self::with_params(ControllerParams::default()))
    }

    fn initialize(&mut self, start_time: f64, log: &mut Log) -> ModelResult {
        let mode = self.params.mode;
        if self.params.gait.switch_time >= 0.5 * self.params.gait.period {
            return Err(ModelError::error("gait.switch_time must be shorter than half of gait.period"));
        }
        self.params.gait.swing.check().map_err(|e| ModelError::error(format!("gait.swing_*: {e}")))?;
        let height = self.params.geometry.nominal_height() + self.params.height_offset;
        self.gait = Some(Gait::new(self.params.gait, self.params.geometry, height));
        self.rates = RateEstimator::default();
        self.feedback = match mode {
            Mode::Pd => None,
            _ => Some(
                Feedback::new(self.params.design, self.params.geometry, self.params.current_limit)
                    .map_err(ModelError::error)?,
            ),
        };
        // The first sample is taken by the first step, from the inputs set for it.
        self.samples = Some(Grid::new(start_time, self.params.period)?);
        self.bump_phase = BumpPhase::Before;
        log.info(format!("controller mode {mode:?}, sample period {} s", self.params.period));
        Ok(())
    }

    /// The whole model through serde (postcard), for fmi2SerializeFMUstate.
    fn serialize(&self) -> Option<ModelResult<Vec<u8>>> {
        Some(fmi2_export::state::encode(self))
    }

    fn deserialize(bytes: &[u8]) -> ModelResult<Self> {
        fmi2_export::state::decode(bytes)
    }

    fn do_step(&mut self, time: f64, step: f64, log: &mut Log) -> ModelResult {
        let mut grid = self.samples.ok_or_else(|| ModelError::error("the controller is not initialised"))?;
        // Samples due in [time, time + step), at t_k = t_start + k·control.period: each uses
        // the inputs set for this step.
        let due = grid.due(time + step)?;
        self.samples = Some(grid);
        for k in due {
            self.sample(grid.point(k), log);
        }
        Ok(())
    }
}
