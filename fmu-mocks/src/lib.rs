//! Two tiny co-simulation models with the hexapod's variable names, for testing the master and
//! the CAN bridge without the real plant and controller: they carry the names of the hexapod
//! connection table and of the bridge's shipped mappings, and dynamics simple enough to be
//! checked by hand. They are built with the project's one FMI implementation (fmi2-export),
//! so every call rule (state machine, value references, ranges, finite values) is the layer's.
//!
//! * [`MockPlant`]: `leg[i].<j>.angle` integrates `leg[i].<j>.current` (angle' = current,
//!   rad/s per A) from `0.01 * (3 (i-1) + j + 1)` rad, `leg[i].<j>.rate` = the current;
//!   `body.y` advances at 0.01 m/s; `body.roll` turns at `mock.tilt_rate` rad/s (default 0);
//!   `body.x` becomes NaN in the step that starts at `mock.nan_time` s (default never), which
//!   the layer refuses with fmi2Error; the other outputs keep their start values. A step that
//!   is not a whole multiple of `physics.step` is refused (fmi2Error, with a message).
//! * [`MockController`]: `leg[i].<j>.current = -MOCK_GAIN * leg[i].<j>.angle` (the input of
//!   the step, computed in doStep), `leg[i].<j>.angle_ref` = 0, `ref.y = body.y`,
//!   `gait.support_set` alternates between 1 and 2 each step.

use fmi2_export::{
    DefaultExperiment, Dependencies, Environment, Log, Model, ModelError, ModelInfo, ModelResult, VariableTable,
    Variables, checks, state,
};
use serde::{Deserialize, Serialize};

/// Leg labels, 1 to 6 as in the paper.
pub const LEGS: [&str; 6] = ["1", "2", "3", "4", "5", "6"];
/// Joint names of a leg.
pub const JOINTS: [&str; 3] = ["rotating", "thigh", "shank"];
/// Gain of the mock controller: current = -MOCK_GAIN * angle (A/rad).
pub const MOCK_GAIN: f64 = 2.0;

fn info(model_name: &'static str, description: &'static str, step_size: f64) -> ModelInfo {
    ModelInfo {
        model_name,
        model_identifier: model_name,
        description,
        package: fmi2_export::package!(),
        default_experiment: Some(DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size }),
        variable_step_size: true,
        dependencies: Dependencies::NONE,
    }
}

/// The mock plant (see the crate documentation).
#[derive(Debug, Clone, Serialize, Deserialize, Variables)]
pub struct MockPlant {
    #[fmi(parameter, name = "physics.step", unit = "s", min = 1e-6, max = 1.0, check = checks::positive)]
    pub physics_step: f64,
    #[fmi(tunable, name = "contact.friction", unit = "1", min = 0.0, max = 10.0)]
    pub friction: f64,
    #[fmi(parameter, name = "terrain.bump.enabled")]
    pub bump: bool,
    #[fmi(parameter, name = "mock.tilt_rate", unit = "rad/s")]
    pub tilt_rate: f64,
    #[fmi(parameter, name = "mock.nan_time", unit = "s", description = "body.x is NaN from this time on")]
    pub nan_time: f64,
    #[fmi(input, group = "joint", name = "leg[{leg}].{joint}.current", index(leg = LEGS, joint = JOINTS), unit = "A")]
    pub current: [[f64; 3]; 6],
    #[fmi(output, group = "joint", name = "leg[{leg}].{joint}.angle", index(leg = LEGS, joint = JOINTS), unit = "rad")]
    pub angle: [[f64; 3]; 6],
    #[fmi(output, group = "joint", name = "leg[{leg}].{joint}.rate", index(leg = LEGS, joint = JOINTS), unit = "rad/s")]
    pub rate: [[f64; 3]; 6],
    #[fmi(output, name = "body.x", unit = "m")]
    pub x: f64,
    #[fmi(output, name = "body.y", unit = "m")]
    pub y: f64,
    #[fmi(output, name = "body.z", unit = "m")]
    pub z: f64,
    #[fmi(output, name = "body.pitch", unit = "rad")]
    pub pitch: f64,
    #[fmi(output, name = "body.roll", unit = "rad")]
    pub roll: f64,
    #[fmi(output, name = "body.yaw", unit = "rad")]
    pub yaw: f64,
    #[fmi(output, name = "body.height", unit = "m")]
    pub height: f64,
    #[fmi(output, group = "foot", name = "leg[{leg}].foot.force", index(leg = LEGS), unit = "N")]
    pub force: [f64; 6],
    #[fmi(output, group = "foot", name = "leg[{leg}].foot.penetration", index(leg = LEGS), unit = "m")]
    pub penetration: [f64; 6],
}

impl Model for MockPlant {
    fn info() -> ModelInfo {
        info("MockPlant", "Test double of HexapodPlant: joints integrate their currents", 0.01)
    }

    fn variables() -> VariableTable<Self> {
        VariableTable::declared()
    }

    fn new(_env: &Environment) -> ModelResult<Self> {
        let mut angle = [[0.0; 3]; 6];
        for (i, leg) in angle.iter_mut().enumerate() {
            for (j, a) in leg.iter_mut().enumerate() {
                *a = 0.01 * (3 * i + j + 1) as f64;
            }
        }
        Ok(MockPlant {
            physics_step: 0.001,
            friction: 0.5,
            bump: false,
            tilt_rate: 0.0,
            nan_time: 1e300,
            current: [[0.0; 3]; 6],
            angle,
            rate: [[0.0; 3]; 6],
            x: 0.0,
            y: 0.0,
            z: 0.3,
            pitch: 0.0,
            roll: 0.0,
            yaw: 0.0,
            height: 0.3,
            force: [40.7; 6],
            penetration: [0.0003; 6],
        })
    }

    fn initialize(&mut self, _start_time: f64, _log: &mut Log) -> ModelResult {
        Ok(())
    }

    fn do_step(&mut self, time: f64, h: f64, _log: &mut Log) -> ModelResult {
        let n = h / self.physics_step;
        if (n - n.round()).abs() > 1e-6 * n.max(1.0) {
            return Err(ModelError::error(format!(
                "fmi2DoStep: the step {h} s is not a multiple of physics.step = {} s",
                self.physics_step
            )));
        }
        self.roll += h * self.tilt_rate;
        if time >= self.nan_time {
            self.x = f64::NAN;
        }
        for (angle, current) in self.angle.iter_mut().flatten().zip(self.current.iter().flatten()) {
            *angle += h * current;
        }
        self.rate = self.current;
        self.y += h * 0.01;
        Ok(())
    }

    fn serialize(&self) -> Option<ModelResult<Vec<u8>>> {
        Some(state::encode(self))
    }

    fn deserialize(bytes: &[u8]) -> ModelResult<Self> {
        state::decode(bytes)
    }
}

/// The mock controller (see the crate documentation).
#[derive(Debug, Clone, Serialize, Deserialize, Variables)]
pub struct MockController {
    #[fmi(parameter, name = "control.period", unit = "s", min = 1e-6, max = 1.0, check = checks::positive)]
    pub period: f64,
    #[fmi(parameter, name = "control.mode", min = 0, max = 3)]
    pub mode: i32,
    #[fmi(tunable, name = "gait.stride", unit = "m")]
    pub stride: f64,
    #[fmi(tunable, name = "gait.cycles", min = 0, max = 1000)]
    pub cycles: i32,
    #[fmi(output, name = "gait.support_set", min = 1, max = 2)]
    pub support_set: i32,
    #[fmi(input, group = "joint", name = "leg[{leg}].{joint}.angle", index(leg = LEGS, joint = JOINTS), unit = "rad")]
    pub angle: [[f64; 3]; 6],
    #[fmi(output, group = "joint", name = "leg[{leg}].{joint}.current", index(leg = LEGS, joint = JOINTS), unit = "A")]
    pub current: [[f64; 3]; 6],
    #[fmi(output, group = "joint", name = "leg[{leg}].{joint}.angle_ref", index(leg = LEGS, joint = JOINTS), unit = "rad")]
    pub angle_ref: [[f64; 3]; 6],
    #[fmi(input, name = "body.pitch", unit = "rad")]
    pub pitch: f64,
    #[fmi(input, name = "body.roll", unit = "rad")]
    pub roll: f64,
    #[fmi(input, name = "body.yaw", unit = "rad")]
    pub yaw: f64,
    #[fmi(input, name = "body.height", unit = "m")]
    pub height: f64,
    #[fmi(input, name = "body.x", unit = "m")]
    pub x: f64,
    #[fmi(input, name = "body.y", unit = "m")]
    pub y: f64,
    #[fmi(output, name = "ref.x", unit = "m")]
    pub ref_x: f64,
    #[fmi(output, name = "ref.y", unit = "m")]
    pub ref_y: f64,
    #[fmi(output, name = "ref.yaw", unit = "rad")]
    pub ref_yaw: f64,
    #[fmi(output, name = "ref.height", unit = "m")]
    pub ref_height: f64,
    #[fmi(output, name = "ref.pitch", unit = "rad")]
    pub ref_pitch: f64,
    #[fmi(output, name = "ref.roll", unit = "rad")]
    pub ref_roll: f64,
    #[fmi(input, name = "leg[{leg}].foot.force", index(leg = LEGS), unit = "N")]
    pub force: [f64; 6],
}

impl Model for MockController {
    fn info() -> ModelInfo {
        info("MockController", "Test double of HexapodController: current = -2 A/rad * angle", 0.01)
    }

    fn variables() -> VariableTable<Self> {
        VariableTable::declared()
    }

    fn new(_env: &Environment) -> ModelResult<Self> {
        Ok(MockController {
            period: 0.01,
            mode: 1,
            stride: 0.1,
            cycles: 4,
            support_set: 1,
            angle: [[0.0; 3]; 6],
            current: [[0.0; 3]; 6],
            angle_ref: [[0.0; 3]; 6],
            pitch: 0.0,
            roll: 0.0,
            yaw: 0.0,
            height: 0.0,
            x: 0.0,
            y: 0.0,
            ref_x: 0.0,
            ref_y: 0.0,
            ref_yaw: 0.0,
            ref_height: 0.3,
            ref_pitch: 0.0,
            ref_roll: 0.0,
            force: [0.0; 6],
        })
    }

    fn initialize(&mut self, _start_time: f64, _log: &mut Log) -> ModelResult {
        Ok(())
    }

    fn do_step(&mut self, _time: f64, _h: f64, _log: &mut Log) -> ModelResult {
        self.support_set = 3 - self.support_set;
        for (current, angle) in self.current.iter_mut().flatten().zip(self.angle.iter().flatten()) {
            *current = -MOCK_GAIN * angle;
        }
        self.ref_y = self.y;
        Ok(())
    }

    fn serialize(&self) -> Option<ModelResult<Vec<u8>>> {
        Some(state::encode(self))
    }

    fn deserialize(bytes: &[u8]) -> ModelResult<Self> {
        state::decode(bytes)
    }
}
