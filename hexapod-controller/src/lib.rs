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
pub mod lqr;
pub mod pd;
pub mod rate;

use fmi2_export::{
    DefaultExperiment, Dependencies, Environment, Grid, Lens, Log, Model, ModelError, ModelInfo, ModelResult,
    VariableTable, lens,
};
use hexapod_model::gait::{Gait, GaitParams, neutral_angles};
use hexapod_model::params::{Geometry, JOINT_NAMES, JOINTS, KP, KV, LEGS};

use feedback::{Feedback, References};
use pd::PdGains;
use rate::RateEstimator;

/// Control modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Gait + PD joint control only.
    Pd = 1,
    /// Gait + PD + posture control (Sec. 4.1).
    Posture = 2,
    /// Gait + PD + posture and walking-directional control (Sec. 4.2, 4.3).
    SixDof = 3,
}

impl Mode {
    fn from_int(v: i32) -> Option<Self> {
        match v {
            1 => Some(Mode::Pd),
            2 => Some(Mode::Posture),
            3 => Some(Mode::SixDof),
            _ => None,
        }
    }
}

/// Table 2 values the LQI designs use (posture model Eq. 3-8, weights of Eq. 14).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DesignParams {
    /// Imaginary impedance of Eq. (3): spring K_e (N/m) and damper C_e (N s/m).
    pub ke: f64,
    pub ce: f64,
    /// Thigh drive of Eq. (5): inertia J (kg m²), viscous damping c (N m s/rad), torque
    /// constant K_t (N m/A).
    pub j: f64,
    pub c: f64,
    pub kt: f64,
    /// Weights of Eq. (14): posture Q on the integrated errors, R on the inputs.
    pub posture_q: f64,
    pub posture_r: f64,
    /// Walking-directional Q and R.
    pub walking_q: f64,
    pub walking_r: f64,
    /// Reference-correction gains of Fig. 13 (Table 2).
    pub kc1: f64,
    pub kc3: f64,
}

impl Default for DesignParams {
    fn default() -> Self {
        Self {
            ke: 1e3,
            ce: 1e2,
            j: 8.34,
            c: 66.2,
            kt: 6.92,
            posture_q: 1e3,
            posture_r: 1.0,
            walking_q: 1e2,
            walking_r: 1.0,
            kc1: 0.035,
            kc3: 0.035,
        }
    }
}

/// All parameters of the controller.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ControllerParams {
    /// Sample period, s.
    pub period: f64,
    pub mode: i32,
    pub gait: GaitParams,
    pub geometry: Geometry,
    /// Offset of the body-height reference from the nominal height, m.
    pub height_offset: f64,
    pub pd: PdGains,
    pub design: DesignParams,
    /// Time constant of the low-pass filter on the joint-rate estimate, s.
    pub rate_filter: f64,
    /// Current limit of the motor drivers, A.
    pub current_limit: f64,
    /// The bump the scenario puts on the ground (Sec. 5.2), as the robot's map knows it.
    pub bump: BumpMap,
    /// Added to the height reference while the CoG is over the bump, m (Sec. 5.2: 0.04).
    pub bump_height_offset: f64,
    /// Foot force above which a swing leg stops moving down, N (Sec. 5.2).
    pub touchdown_force: f64,
}

/// Where the bump is: its leading edge and length along y (m).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BumpMap {
    pub enabled: bool,
    pub start_y: f64,
    pub length: f64,
}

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

impl Default for ControllerParams {
    fn default() -> Self {
        Self {
            period: 0.01,
            mode: Mode::Pd as i32,
            gait: GaitParams::default(),
            geometry: Geometry::default(),
            height_offset: 0.0,
            pd: PdGains { kp: KP, kv: KV, case_a_scale: 1.0 },
            design: DesignParams::default(),
            rate_filter: 0.02,
            current_limit: 10.0,
            bump: BumpMap { enabled: false, start_y: 0.425, length: 0.7 },
            bump_height_offset: 0.04,
            touchdown_force: 20.0,
        }
    }
}

/// Sensor inputs (what the robot's sensors measure).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Inputs {
    /// Encoders, rad.
    pub angle: [[f64; JOINTS]; LEGS],
    /// Posture sensor, rad.
    pub pitch: f64,
    pub roll: f64,
    /// Body-height sensor, m.
    pub height: f64,
    /// Laser range finder: x, y (m) and yaw (rad).
    pub x: f64,
    pub y: f64,
    pub yaw: f64,
    /// Foot force sensors, N.
    pub foot_force: [f64; LEGS],
}

/// Outputs.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Outputs {
    /// Motor current commands, A.
    pub current: [[f64; JOINTS]; LEGS],
    /// Joint-angle references (rad) and the controller's joint-rate estimates (rad/s).
    pub angle_ref: [[f64; JOINTS]; LEGS],
    pub rate_estimate: [[f64; JOINTS]; LEGS],
    /// Body references: x, y, height (m); yaw, pitch, roll (rad).
    pub ref_x: f64,
    pub ref_y: f64,
    pub ref_height: f64,
    pub ref_yaw: f64,
    pub ref_pitch: f64,
    pub ref_roll: f64,
    /// Phase within the walking cycle (0..1) and support set (1 = I, IV, V; 2 = II, III, VI).
    pub phase: f64,
    pub support_set: i32,
    /// Whether each leg is swinging.
    pub swinging: [bool; LEGS],
    /// Feedback quantities of Figs. 16-19: the rotating-link FB torque τ_i1 (N m, Fig. 17),
    /// the thigh FB current i_ai2 of the posture control (A, Fig. 18) and the FB force F_ixy
    /// of the walking-directional control (N, Fig. 19). Zero in mode 1 (no feedback).
    pub fb_torque: [f64; LEGS],
    pub fb_current: [f64; LEGS],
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
            ref_height: Geometry::default().nominal_height(),
            ref_yaw: 0.0,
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

/// The controller model.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
pub struct Controller {
    pub params: ControllerParams,
    pub inputs: Inputs,
    pub out: Outputs,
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
        let mode = Mode::from_int(p.mode).unwrap_or(Mode::Pd);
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

/// A row of the reference outputs' table: name, unit, description and the getter.
type OutputRow = (&'static str, &'static str, &'static str, fn(&Outputs) -> f64);

type Field = Lens<ControllerParams>;

/// The physical range of a parameter, declared as its min/max in the model description and
/// checked by the FMI layer at every set; `above` excludes the minimum itself (a period, a
/// design weight that must be positive). The bounds follow the rule of docs/decisions.md,
/// "Parameter ranges": what a robot of this kind can physically have, with room for sweeps.
#[derive(Clone, Copy)]
struct Range {
    min: f64,
    max: f64,
    above: bool,
}

/// [min, max].
const fn within(min: f64, max: f64) -> Range {
    Range { min, max, above: false }
}

/// (min, max]: the minimum itself is excluded.
const fn above(min: f64, max: f64) -> Range {
    Range { min, max, above: true }
}

const ANGLE: Range = within(-std::f64::consts::PI, std::f64::consts::PI);
const FRACTION: Range = within(0.0, 1.0);

/// Declares a Real parameter stored in a field of [`ControllerParams`].
fn real_param(
    t: &mut VariableTable<Controller>,
    name: &str,
    unit: &'static str,
    description: &str,
    (get, field): Field,
    range: Range,
) {
    let owned = name.to_string();
    t.real(name, move |m: &Controller| get(&m.params))
        .parameter()
        .unit(unit)
        .min(range.min)
        .max(range.max)
        .description(description)
        .set_real(move |m, v| {
            if range.above && v <= range.min {
                return Err(ModelError::error(format!("{owned} must be > {}, got {v}", range.min)));
            }
            *field(&mut m.params) = v;
            Ok(())
        });
}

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
        let mut t = VariableTable::new();
        // Inputs: the sensors.
        for leg in 0..LEGS {
            for j in 0..JOINTS {
                t.real(format!("leg[{}].{}.angle", leg + 1, JOINT_NAMES[j]), move |m: &Controller| {
                    m.inputs.angle[leg][j]
                })
                .input()
                .unit("rad")
                .min(ANGLE.min)
                .max(ANGLE.max)
                .description("encoder: joint angle")
                .set_real(move |m, v| {
                    m.inputs.angle[leg][j] = v;
                    Ok(())
                });
            }
        }
        let sensors: [(&str, &str, &str, Lens<Inputs>, Range); 6] = [
            ("body.pitch", "rad", "posture sensor: pitch (front up positive)", lens!(Inputs: pitch), ANGLE),
            ("body.roll", "rad", "posture sensor: roll (right side up positive)", lens!(Inputs: roll), ANGLE),
            (
                "body.height",
                "m",
                "body-height sensor: CoG height above the starting ground level",
                lens!(Inputs: height),
                within(-1.0, 2.0),
            ),
            ("body.x", "m", "laser range finder: CoG x", lens!(Inputs: x), within(-1e3, 1e3)),
            ("body.y", "m", "laser range finder: CoG y (travel direction)", lens!(Inputs: y), within(-1e3, 1e3)),
            ("body.yaw", "rad", "laser range finder: yaw", lens!(Inputs: yaw), ANGLE),
        ];
        for (name, unit, desc, (get, field), range) in sensors {
            t.real(name, move |m: &Controller| get(&m.inputs))
                .input()
                .unit(unit)
                .min(range.min)
                .max(range.max)
                .description(desc)
                .set_real(move |m, v| {
                    *field(&mut m.inputs) = v;
                    Ok(())
                });
        }
        for leg in 0..LEGS {
            t.real(format!("leg[{}].foot.force", leg + 1), move |m: &Controller| m.inputs.foot_force[leg])
                .input()
                .unit("N")
                .min(-1e4)
                .max(1e4)
                .description("foot force sensor: normal force")
                .set_real(move |m, v| {
                    m.inputs.foot_force[leg] = v;
                    Ok(())
                });
        }

        // Outputs.
        for leg in 0..LEGS {
            for j in 0..JOINTS {
                let n = format!("leg[{}].{}", leg + 1, JOINT_NAMES[j]);
                t.real(format!("{n}.current"), move |m: &Controller| m.out.current[leg][j])
                    .output()
                    .unit("A")
                    .description("motor current command");
                t.real(format!("{n}.angle_ref"), move |m: &Controller| m.out.angle_ref[leg][j])
                    .output()
                    .unit("rad")
                    .description("joint-angle reference (gait through inverse kinematics)");
                t.real(format!("{n}.rate_estimate"), move |m: &Controller| m.out.rate_estimate[leg][j])
                    .output()
                    .unit("rad/s")
                    .description("joint rate estimated from the encoder angles");
            }
        }
        let refs: [OutputRow; 7] = [
            ("ref.x", "m", "body x reference", |o| o.ref_x),
            ("ref.y", "m", "body y reference", |o| o.ref_y),
            ("ref.yaw", "rad", "yaw reference", |o| o.ref_yaw),
            ("ref.height", "m", "body-height reference", |o| o.ref_height),
            ("ref.pitch", "rad", "pitch reference", |o| o.ref_pitch),
            ("ref.roll", "rad", "roll reference", |o| o.ref_roll),
            ("gait.phase", "1", "phase within the walking cycle, 0..1", |o| o.phase),
        ];
        for (name, unit, desc, f) in refs {
            t.real(name, move |m: &Controller| f(&m.out)).output().unit(unit).description(desc);
        }
        t.integer("gait.support_set", |m: &Controller| m.out.support_set)
            .output()
            .description("support set: 1 = legs I, IV, V; 2 = legs II, III, VI");
        for leg in 0..LEGS {
            let n = format!("leg[{}]", leg + 1);
            t.boolean(format!("{n}.swinging"), move |m: &Controller| m.out.swinging[leg])
                .output()
                .description("the leg is in its swing phase");
            t.real(format!("{n}.rotating.fb_torque"), move |m: &Controller| m.out.fb_torque[leg])
                .output()
                .unit("N.m")
                .description("FB torque tau_i1 of the walking-directional control (Fig. 17); 0 in modes 1, 2");
            t.real(format!("{n}.thigh.fb_current"), move |m: &Controller| m.out.fb_current[leg])
                .output()
                .unit("A")
                .description("thigh FB current i_ai2 of the posture control (Fig. 18); 0 in mode 1");
            t.real(format!("{n}.fb_force_xy"), move |m: &Controller| m.out.fb_force[leg])
                .output()
                .unit("N")
                .description("FB force F_ixy of the walking-directional control (Fig. 19); 0 in modes 1, 2");
        }

        // Parameters.
        real_param(
            &mut t,
            "control.period",
            "s",
            "sample period (10 ms fits the CAN layout into 26 % of 1 Mbit/s; docs/decisions.md)",
            lens!(ControllerParams: period),
            above(0.0, 1.0),
        );
        t.integer("control.mode", |m: &Controller| m.params.mode)
            .parameter()
            .min(1.0)
            .max(3.0)
            .description("1 = gait + PD only; 2 = gait + PD + posture control; 3 = 6-DoF control (posture + walking-directional)")
            .set_integer(|m, v| {
                m.params.mode = v;
                Ok(())
            });
        real_param(
            &mut t,
            "control.rate_filter",
            "s",
            "time constant of the low-pass filter on the joint-rate estimate",
            lens!(ControllerParams: rate_filter),
            within(0.0, 10.0),
        );
        real_param(
            &mut t,
            "control.current_limit",
            "A",
            "motor-driver current limit",
            lens!(ControllerParams: current_limit),
            above(0.0, 100.0),
        );
        real_param(
            &mut t,
            "gait.period",
            "s",
            "walking cycle period T",
            lens!(ControllerParams: gait.period),
            above(0.0, 600.0),
        );
        real_param(
            &mut t,
            "gait.stride",
            "m",
            "body travel per walking cycle (the paper's '10 cm per step'; docs/decisions.md)",
            lens!(ControllerParams: gait.stride),
            within(0.0, 1.0),
        );
        real_param(
            &mut t,
            "gait.swing_height",
            "m",
            "height the sole rises in swing",
            lens!(ControllerParams: gait.swing_height),
            within(0.0, 0.3),
        );
        real_param(
            &mut t,
            "gait.switch_time",
            "s",
            "support-switching interval with all six feet down",
            lens!(ControllerParams: gait.switch_time),
            within(0.0, 300.0),
        );
        real_param(
            &mut t,
            "gait.start_time",
            "s",
            "time walking starts",
            lens!(ControllerParams: gait.start_time),
            within(0.0, 1e6),
        );
        real_param(
            &mut t,
            "gait.neutral_front_angle",
            "rad",
            "neutral rotating angle of the front legs (rear: its negative)",
            lens!(ControllerParams: gait.neutral_front_angle),
            within(-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2),
        );
        real_param(
            &mut t,
            "gait.height_offset",
            "m",
            "body-height reference minus the nominal height l_is + l_3 + l_4",
            lens!(ControllerParams: height_offset),
            within(-0.3, 0.3),
        );
        t.integer("gait.cycles", |m: &Controller| m.params.gait.cycles as i32)
            .parameter()
            .min(0.0)
            .max(1e6)
            .description("number of walking cycles (0: stand still)")
            .set_integer(|m, v| {
                m.params.gait.cycles =
                    u32::try_from(v).map_err(|_| ModelError::error(format!("gait.cycles must be ≥ 0, got {v}")))?;
                Ok(())
            });
        t.boolean("terrain.bump.enabled", |m: &Controller| m.params.bump.enabled)
            .parameter()
            .description("the robot's map has a bump (set as on the plant)")
            .set_boolean(|m, v| {
                m.params.bump.enabled = v;
                Ok(())
            });
        real_param(
            &mut t,
            "terrain.bump.start_y",
            "m",
            "y of the bump's leading edge (as on the plant)",
            lens!(ControllerParams: bump.start_y),
            within(-100.0, 100.0),
        );
        real_param(
            &mut t,
            "terrain.bump.length",
            "m",
            "bump extent along y (as on the plant)",
            lens!(ControllerParams: bump.length),
            within(0.0, 100.0),
        );
        real_param(
            &mut t,
            "gait.bump_height_offset",
            "m",
            "added to the height reference while the CoG is over the bump (Sec. 5.2: 0.04)",
            lens!(ControllerParams: bump_height_offset),
            within(-0.3, 0.3),
        );
        real_param(
            &mut t,
            "gait.touchdown_force",
            "N",
            "foot force above which a swing leg stops moving down",
            lens!(ControllerParams: touchdown_force),
            above(0.0, 1e3),
        );
        real_param(
            &mut t,
            "geometry.l1",
            "m",
            "rotating-link length l_1 (blank in Table 1)",
            lens!(ControllerParams: geometry.l1),
            within(0.0, 1.0),
        );
        real_param(
            &mut t,
            "geometry.lis",
            "m",
            "knee offset l_is (blank in Table 1)",
            lens!(ControllerParams: geometry.lis),
            within(0.0, 1.0),
        );
        let gains: [(&str, &str, &str, Field); 6] = [
            ("pd.kp[1]", "A/rad", "proportional gain K_p1, rotating link (Table 2)", lens!(ControllerParams: pd.kp[0])),
            ("pd.kp[2]", "A/rad", "proportional gain K_p2, thigh (Table 2)", lens!(ControllerParams: pd.kp[1])),
            ("pd.kp[3]", "A/rad", "proportional gain K_p3, shank (Table 2)", lens!(ControllerParams: pd.kp[2])),
            ("pd.kv[1]", "A.s/rad", "velocity gain K_v1, rotating link (Table 2)", lens!(ControllerParams: pd.kv[0])),
            ("pd.kv[2]", "A.s/rad", "velocity gain K_v2, thigh (Table 2)", lens!(ControllerParams: pd.kv[1])),
            ("pd.kv[3]", "A.s/rad", "velocity gain K_v3, shank (Table 2)", lens!(ControllerParams: pd.kv[2])),
        ];
        for (name, unit, desc, field) in gains {
            let range = if name.starts_with("pd.kp") { within(0.0, 1e4) } else { within(0.0, 1e3) };
            real_param(&mut t, name, unit, desc, field, range);
        }
        real_param(
            &mut t,
            "pd.case_a_scale",
            "1",
            "factor on K_p1, K_v1 of legs II, IV, VI (Case A: 0.5)",
            lens!(ControllerParams: pd.case_a_scale),
            within(0.0, 10.0),
        );
        let design: [(&str, &str, &str, Field, Range); 11] = [
            (
                "posture.Ke",
                "N/m",
                "imaginary spring K_e of Eq. (3) (Table 2)",
                lens!(ControllerParams: design.ke),
                above(0.0, 1e9),
            ),
            (
                "posture.Ce",
                "N.s/m",
                "imaginary damper C_e of Eq. (3) (Table 2)",
                lens!(ControllerParams: design.ce),
                above(0.0, 1e9),
            ),
            (
                "posture.J",
                "kg.m2",
                "thigh drive inertia J of Eq. (5) (Table 2)",
                lens!(ControllerParams: design.j),
                above(0.0, 100.0),
            ),
            (
                "posture.c",
                "N.m.s/rad",
                "thigh drive damping c of Eq. (5) (Table 2)",
                lens!(ControllerParams: design.c),
                above(0.0, 1e4),
            ),
            (
                "posture.Kt",
                "N.m/A",
                "torque constant K_t of Eq. (5) (Table 2: 6.92; Sec. 5 also uses 1)",
                lens!(ControllerParams: design.kt),
                above(0.0, 100.0),
            ),
            (
                "posture.q",
                "1",
                "posture LQI weight on the integrated errors, Eq. (14) (Table 2: 1e3)",
                lens!(ControllerParams: design.posture_q),
                above(0.0, 1e12),
            ),
            (
                "posture.r",
                "1",
                "posture LQI weight on the inputs, Eq. (14) (Table 2: 1)",
                lens!(ControllerParams: design.posture_r),
                above(0.0, 1e12),
            ),
            (
                "walking.q",
                "1",
                "walking LQI weight on the integrated errors, Eq. (14) (Table 2: 1e2)",
                lens!(ControllerParams: design.walking_q),
                above(0.0, 1e12),
            ),
            (
                "walking.r",
                "1",
                "walking LQI weight on the inputs, Eq. (14) (Table 2: 1)",
                lens!(ControllerParams: design.walking_r),
                above(0.0, 1e12),
            ),
            (
                "correction.Kc1",
                "1",
                "reference-correction gain K_c1 of Fig. 13 (Table 2)",
                lens!(ControllerParams: design.kc1),
                above(0.0, 1e3),
            ),
            (
                "correction.Kc3",
                "1",
                "reference-correction gain K_c3 of Fig. 13 (Table 2)",
                lens!(ControllerParams: design.kc3),
                above(0.0, 1e3),
            ),
        ];
        for (name, unit, desc, field, range) in design {
            real_param(&mut t, name, unit, desc, field, range);
        }
        // Appended at the end, so the value references of the earlier variables stay as they were.
        let swing: [(&str, &str, Field); 4] = [
            (
                "gait.swing_rise",
                "fraction of the swing in which the sole rises",
                lens!(ControllerParams: gait.swing.rise),
            ),
            (
                "gait.swing_descent",
                "fraction of the swing in which the sole comes down (at its end)",
                lens!(ControllerParams: gait.swing.descent),
            ),
            (
                "gait.swing_travel_start",
                "fraction of the swing at which the sole starts to move forward",
                lens!(ControllerParams: gait.swing.travel_start),
            ),
            (
                "gait.swing_travel_end",
                "fraction of the swing at which the sole stops moving forward (docs/decisions.md, Swing profile)",
                lens!(ControllerParams: gait.swing.travel_end),
            ),
        ];
        for (name, desc, field) in swing {
            real_param(&mut t, name, "1", desc, field, FRACTION);
        }
        t.integer("gait.first_swing", |m: &Controller| m.params.gait.first_swing as i32 + 1)
            .parameter()
            .min(1.0)
            .max(2.0)
            .description("support set that swings first: 1 = legs I, IV, V; 2 = legs II, III, VI (Fig. 5)")
            .set_integer(|m, v| {
                m.params.gait.first_swing = match v {
                    1 | 2 => v as usize - 1,
                    _ => return Err(ModelError::error(format!("gait.first_swing must be 1 or 2, got {v}"))),
                };
                Ok(())
            });
        t
    }

    fn new(_env: &Environment) -> ModelResult<Self> {
        Ok(Self::with_params(ControllerParams::default()))
    }

    fn initialize(&mut self, start_time: f64, log: &mut Log) -> ModelResult {
        let mode = Mode::from_int(self.params.mode)
            .ok_or_else(|| ModelError::error(format!("control.mode must be 1, 2 or 3, got {}", self.params.mode)))?;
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
