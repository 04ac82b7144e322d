//! The controller's inputs (the robot's sensors) and outputs; each field declares its FMI
//! variable(s), in the order of their value references.

use fmi2_export::Variables;
use hexapod_model::gait::{GaitParams, neutral_angles};
use hexapod_model::params::{Geometry, JOINT_NAMES, JOINTS, LEG_LABELS, LEGS};

use crate::correction::Corrected;
use crate::estimate::Estimate;
use crate::feedback::Command;
use crate::plan::Plan;

const PI: f64 = std::f64::consts::PI;

/// Sensor inputs (what the robot's sensors measure).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize, Variables)]
pub struct Inputs {
    /// Encoders, rad.
    #[fmi(input, name = "leg[{leg}].{joint}.angle", index(leg = LEG_LABELS, joint = JOINT_NAMES), unit = "rad",
          min = -PI, max = PI, description = "encoder: joint angle")]
    pub angle: [[f64; JOINTS]; LEGS],
    /// Posture sensor, rad.
    #[fmi(input, name = "body.pitch", unit = "rad", min = -PI, max = PI,
          description = "posture sensor: pitch (front up positive)")]
    pub pitch: f64,
    #[fmi(input, name = "body.roll", unit = "rad", min = -PI, max = PI,
          description = "posture sensor: roll (right side up positive)")]
    pub roll: f64,
    /// Body-height sensor, m.
    #[fmi(input, name = "body.height", unit = "m", min = -1.0, max = 2.0,
          description = "body-height sensor: CoG height above the starting ground level")]
    pub height: f64,
    /// Laser range finder: x, y (m) and yaw (rad).
    #[fmi(input, name = "body.x", unit = "m", min = -1e3, max = 1e3, description = "laser range finder: CoG x")]
    pub x: f64,
    #[fmi(input, name = "body.y", unit = "m", min = -1e3, max = 1e3,
          description = "laser range finder: CoG y (travel direction)")]
    pub y: f64,
    #[fmi(input, name = "body.yaw", unit = "rad", min = -PI, max = PI, description = "laser range finder: yaw")]
    pub yaw: f64,
    /// Foot force sensors, N.
    #[fmi(input, name = "leg[{leg}].foot.force", index(leg = LEG_LABELS), unit = "N", min = -1e4, max = 1e4,
          description = "foot force sensor: normal force")]
    pub foot_force: [f64; LEGS],
}

/// Outputs.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, Variables)]
pub struct Outputs {
    /// Motor current commands, A.
    #[fmi(output, group = "joint", name = "leg[{leg}].{joint}.current", index(leg = LEG_LABELS, joint = JOINT_NAMES),
          unit = "A", description = "motor current command")]
    pub current: [[f64; JOINTS]; LEGS],
    /// Joint-angle references (rad) and the controller's joint-rate estimates (rad/s).
    #[fmi(output, group = "joint", name = "leg[{leg}].{joint}.angle_ref",
          index(leg = LEG_LABELS, joint = JOINT_NAMES), unit = "rad",
          description = "joint-angle reference (gait through inverse kinematics)")]
    pub angle_ref: [[f64; JOINTS]; LEGS],
    #[fmi(output, group = "joint", name = "leg[{leg}].{joint}.rate_estimate",
          index(leg = LEG_LABELS, joint = JOINT_NAMES), unit = "rad/s",
          description = "joint rate estimated from the encoder angles")]
    pub rate_estimate: [[f64; JOINTS]; LEGS],
    /// Body references: x, y, height (m); yaw, pitch, roll (rad).
    #[fmi(output, name = "ref.x", unit = "m", description = "body x reference")]
    pub ref_x: f64,
    #[fmi(output, name = "ref.y", unit = "m", description = "body y reference")]
    pub ref_y: f64,
    #[fmi(output, name = "ref.yaw", unit = "rad", description = "yaw reference")]
    pub ref_yaw: f64,
    #[fmi(output, name = "ref.height", unit = "m", description = "body-height reference")]
    pub ref_height: f64,
    #[fmi(output, name = "ref.pitch", unit = "rad", description = "pitch reference")]
    pub ref_pitch: f64,
    #[fmi(output, name = "ref.roll", unit = "rad", description = "roll reference")]
    pub ref_roll: f64,
    /// Phase within the walking cycle (0..1) and support set (1 = I, IV, V; 2 = II, III, VI).
    #[fmi(output, name = "gait.phase", unit = "1", description = "phase within the walking cycle, 0..1")]
    pub phase: f64,
    #[fmi(output, name = "gait.support_set", description = "support set: 1 = legs I, IV, V; 2 = legs II, III, VI")]
    pub support_set: i32,
    /// Whether each leg is swinging.
    #[fmi(output, group = "leg", name = "leg[{leg}].swinging", index(leg = LEG_LABELS),
          description = "the leg is in its swing phase")]
    pub swinging: [bool; LEGS],
    /// Feedback quantities of Figs. 16-19: the rotating-link FB torque τ_i1 (N m, Fig. 17),
    /// the thigh FB current i_ai2 of the posture control (A, Fig. 18) and the FB force F_ixy
    /// of the walking-directional control (N, Fig. 19). Zero in mode 1 (no feedback).
    #[fmi(output, group = "leg", name = "leg[{leg}].rotating.fb_torque", index(leg = LEG_LABELS), unit = "N.m",
          description = "FB torque tau_i1 of the walking-directional control (Fig. 17); 0 in modes 1, 2")]
    pub fb_torque: [f64; LEGS],
    #[fmi(output, group = "leg", name = "leg[{leg}].thigh.fb_current", index(leg = LEG_LABELS), unit = "A",
          description = "thigh FB current i_ai2 of the posture control (Fig. 18); 0 in mode 1")]
    pub fb_current: [f64; LEGS],
    #[fmi(output, group = "leg", name = "leg[{leg}].fb_force_xy", index(leg = LEG_LABELS), unit = "N",
          description = "FB force F_ixy of the walking-directional control (Fig. 19); 0 in modes 1, 2")]
    pub fb_force: [f64; LEGS],
}

impl Default for Outputs {
    fn default() -> Self {
        Self {
            current: [[0.0; JOINTS]; LEGS],
            angle_ref: neutral_angles(&GaitParams::default()),
            rate_estimate: [[0.0; JOINTS]; LEGS],
            ref_x: 0.0,
            ref_y: 0.0,
            ref_yaw: 0.0,
            ref_height: Geometry::default().nominal_height(),
            ref_pitch: 0.0,
            ref_roll: 0.0,
            phase: 0.0,
            support_set: 1,
            swinging: [false; LEGS],
            fb_torque: [0.0; LEGS],
            fb_current: [0.0; LEGS],
            fb_force: [0.0; LEGS],
        }
    }
}

impl Outputs {
    /// The outputs of one sample: the limited motor currents (A) and what the stages gave.
    pub(crate) fn record(
        &mut self,
        plan: &Plan,
        corrected: &Corrected,
        measured: &Estimate,
        cmd: &Command,
        current: [[f64; JOINTS]; LEGS],
    ) {
        let gait = &plan.gait;
        self.current = current;
        self.angle_ref = corrected.angles;
        self.rate_estimate = measured.joint_rates;
        self.swinging = gait.swinging;
        self.fb_torque = cmd.torque;
        self.fb_current = cmd.posture_current;
        self.fb_force = cmd.force;
        self.ref_x = gait.body.x;
        self.ref_y = gait.body.y;
        self.ref_height = gait.body.z;
        self.ref_yaw = gait.body.yaw;
        self.ref_pitch = gait.body.pitch;
        self.ref_roll = gait.body.roll;
        self.phase = gait.phase;
        self.support_set = gait.support_set as i32 + 1;
    }
}
