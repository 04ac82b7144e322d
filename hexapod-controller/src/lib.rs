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

pub mod correction;
pub mod design;
pub mod estimate;
pub mod feedback;
pub mod io;
pub mod limits;
pub mod lqr;
pub mod params;
pub mod pd;
pub mod plan;
pub mod rate;

use fmi2_export::{
    DefaultExperiment, Dependencies, Environment, Grid, Log, Model, ModelError, ModelInfo, ModelResult, VariableTable,
    Variables,
};
use hexapod_model::gait::Gait;

use correction::Corrections;
use estimate::Estimator;
use feedback::{Command, Feedback, References};
pub use io::{Inputs, Outputs};
pub use params::{BumpMap, ControllerParams, DesignParams, Mode};
use pd::JointTargets;
use plan::Planner;

/// The controller model: its inputs, outputs and parameters declare its FMI variables (in
/// this order of value references). The other fields are the state of its stages.
#[derive(Clone, serde::Serialize, serde::Deserialize, Variables)]
pub struct Controller {
    #[fmi(flatten)]
    pub inputs: Inputs,
    #[fmi(flatten)]
    pub out: Outputs,
    #[fmi(flatten)]
    pub params: ControllerParams,
    estimator: Estimator,
    planner: Option<Planner>,
    feedback: Option<Feedback>,
    corrections: Corrections,
    /// Whether inverse kinematics had to clamp a target (reported once).
    ik_clamp_reported: bool,
    /// The sample instants t_start + k·control.period (from initialisation on).
    samples: Option<Grid>,
}

impl Controller {
    fn with_params(params: ControllerParams) -> Self {
        Self {
            params,
            inputs: Inputs::default(),
            out: Outputs::default(),
            estimator: Estimator::default(),
            planner: None,
            feedback: None,
            corrections: Corrections::default(),
            ik_clamp_reported: false,
            samples: None,
        }
    }

    /// The designs the controller runs with (after initialisation).
    pub fn designs(&self) -> Option<&design::Designs> {
        self.feedback.as_ref().map(|f| f.designs())
    }

    /// One control sample at time t (s), from the current inputs: estimate → plan → feedback
    /// → corrections → joint control → limits (Fig. 12).
    fn sample(&mut self, t: f64, log: &mut Log) {
        let Some(planner) = self.planner.as_mut() else { return };
        let p = &self.params;
        let nominal_height = p.geometry.nominal_height();
        let measured = self.estimator.update(&self.inputs, p.period, p.rate_filter, nominal_height);
        let plan = planner.update(t, &measured, p);
        if plan.out_of_reach && !self.ik_clamp_reported {
            log.warning(format!("t = {t} s: a sole target was out of reach; the leg stretches towards it"));
            self.ik_clamp_reported = true;
        }
        let refs = References::of(&plan, nominal_height);
        let cmd = match (p.mode, self.feedback.as_mut()) {
            (Mode::Pd, _) | (_, None) => Command::default(),
            (mode, Some(fb)) => fb.update(plan.gait.support_set, mode == Mode::SixDof, &measured, &refs, p.period),
        };
        let conversion = correction::convert(&cmd, &measured.angles, &p.design, &p.geometry);
        let corrected = self.corrections.update(&plan, &conversion, &p.gait.swing);
        let thigh_current = std::array::from_fn(|leg| cmd.posture_current[leg] + corrected.interference_current[leg]);
        let targets = JointTargets {
            angles: &corrected.angles,
            rates: &plan.angle_rates,
            accelerations: &plan.angle_accelerations,
            feedforward: p.feedforward,
            thigh_current: &thigh_current,
        };
        let currents = limits::currents(&pd::currents(&p.pd, &targets, &measured), p.current_limit);
        self.out.record(&plan, &corrected, &measured, &cmd, currents);
    }
}

impl Model for Controller {
    fn info() -> ModelInfo {
        ModelInfo {
            model_name: "HexapodController",
            model_identifier: "HexapodController",
            description: "Controller of the six-legged robot: tripod gait (Sec. 3), PD joint control (Eq. 22); posture LQI (Sec. 4.1; control.mode 2, 3) and walking-directional LQI with the reference corrections of Fig. 13 (Sec. 4.2-4.3; control.mode 3)",
            package: fmi2_export::package!(),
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
        self.planner = Some(Planner::new(Gait::new(self.params.gait, self.params.geometry, height)));
        self.estimator = Estimator::default();
        self.corrections = Corrections::default();
        self.feedback = match mode {
            Mode::Pd => None,
            _ => Some(
                Feedback::new(self.params.design, self.params.geometry, self.params.current_limit)
                    .map_err(ModelError::error)?,
            ),
        };
        // The first sample is taken by the first step, from the inputs set for it.
        self.samples = Some(Grid::new(start_time, self.params.period)?);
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
