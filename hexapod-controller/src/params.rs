//! The controller's parameters; each field declares its FMI parameter(s).
//!
//! Ranges follow the rule of docs/decisions.md, "Parameter ranges": what a robot of this kind
//! can physically have, with room for sweeps. The FMI layer checks min/max at every set;
//! `check = checks::positive` also excludes the minimum 0 itself (a period, a weight).

use fmi2_export::{OneBased, Scalar, Variables, checks};
use hexapod_model::gait::GaitParams;
use hexapod_model::params::{Geometry, KP, KV};

use crate::pd::PdGains;

const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;

/// Control modes (`control.mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Mode {
    /// Gait + PD joint control only.
    Pd = 1,
    /// Gait + PD + posture control (Sec. 4.1).
    Posture = 2,
    /// Gait + PD + posture and walking-directional control (Sec. 4.2, 4.3).
    SixDof = 3,
}

impl Scalar for Mode {
    type Fmi = i32;
    fn to_fmi(&self) -> i32 {
        *self as i32
    }
    fn from_fmi(v: i32) -> Result<Self, String> {
        match v {
            1 => Ok(Mode::Pd),
            2 => Ok(Mode::Posture),
            3 => Ok(Mode::SixDof),
            _ => Err("must be 1, 2 or 3".to_string()),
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

/// Where the bump is on the robot's map: its leading edge and length along y (m).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BumpMap {
    pub enabled: bool,
    pub start_y: f64,
    pub length: f64,
}

/// All parameters of the controller, in the order of their value references.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, Variables)]
pub struct ControllerParams {
    /// Sample period, s.
    #[fmi(parameter, name = "control.period", unit = "s", min = 0.0, max = 1.0, check = checks::positive,
          description = "sample period (10 ms fits the CAN layout into 26 % of 1 Mbit/s; docs/decisions.md)")]
    pub period: f64,
    #[fmi(
        parameter,
        name = "control.mode",
        min = 1,
        max = 3,
        description = "1 = gait + PD only; 2 = gait + PD + posture control; 3 = 6-DoF control (posture + walking-directional)"
    )]
    pub mode: Mode,
    /// Time constant of the low-pass filter on the joint-rate estimate, s.
    #[fmi(
        parameter,
        name = "control.rate_filter",
        unit = "s",
        min = 0.0,
        max = 10.0,
        description = "time constant of the low-pass filter on the joint-rate estimate"
    )]
    pub rate_filter: f64,
    /// Current limit of the motor drivers, A.
    #[fmi(parameter, name = "control.current_limit", unit = "A", min = 0.0, max = 100.0, check = checks::positive,
          description = "motor-driver current limit")]
    pub current_limit: f64,
    #[fmi(parameter, name = "gait.period", path = period, unit = "s", min = 0.0, max = 600.0,
          check = checks::positive, description = "walking cycle period T")]
    #[fmi(parameter, name = "gait.stride", path = stride, unit = "m", min = 0.0, max = 1.0,
          description = "body travel per walking cycle (the paper's '10 cm per step'; docs/decisions.md)")]
    #[fmi(parameter, name = "gait.swing_height", path = swing_height, unit = "m", min = 0.0, max = 0.3,
          description = "height the sole rises in swing")]
    #[fmi(parameter, name = "gait.switch_time", path = switch_time, unit = "s", min = 0.0, max = 300.0,
          description = "support-switching interval with all six feet down")]
    #[fmi(parameter, name = "gait.start_time", path = start_time, unit = "s", min = 0.0, max = 1e6,
          description = "time walking starts")]
    #[fmi(parameter, name = "gait.neutral_front_angle", path = neutral_front_angle, unit = "rad", min = -HALF_PI,
          max = HALF_PI, description = "neutral rotating angle of the front legs (rear: its negative)")]
    #[fmi(parameter, name = "gait.cycles", path = cycles, min = 0, max = 1e6,
          description = "number of walking cycles (0: stand still)")]
    #[fmi(parameter, name = "gait.swing_rise", path = swing.rise, unit = "1", min = 0.0, max = 1.0,
          description = "fraction of the swing in which the sole rises")]
    #[fmi(parameter, name = "gait.swing_descent", path = swing.descent, unit = "1", min = 0.0, max = 1.0,
          description = "fraction of the swing in which the sole comes down (at its end)")]
    #[fmi(parameter, name = "gait.swing_travel_start", path = swing.travel_start, unit = "1", min = 0.0, max = 1.0,
          description = "fraction of the swing at which the sole starts to move forward")]
    #[fmi(parameter, name = "gait.swing_travel_end", path = swing.travel_end, unit = "1", min = 0.0, max = 1.0,
          description = "fraction of the swing at which the sole stops moving forward (docs/decisions.md, Swing profile)")]
    #[fmi(parameter, name = "gait.first_swing", path = first_swing, with = OneBased, min = 1, max = 2,
          description = "support set that swings first: 1 = legs I, IV, V; 2 = legs II, III, VI (Fig. 5)")]
    pub gait: GaitParams,
    /// Offset of the body-height reference from the nominal height, m.
    #[fmi(parameter, name = "gait.height_offset", unit = "m", min = -0.3, max = 0.3,
          description = "body-height reference minus the nominal height l_is + l_3 + l_4")]
    pub height_offset: f64,
    /// The bump the scenario puts on the ground (Sec. 5.2), as the robot's map knows it.
    #[fmi(parameter, name = "terrain.bump.enabled", path = enabled,
          description = "the robot's map has a bump (set as on the plant)")]
    #[fmi(parameter, name = "terrain.bump.start_y", path = start_y, unit = "m", min = -100.0, max = 100.0,
          description = "y of the bump's leading edge (as on the plant)")]
    #[fmi(parameter, name = "terrain.bump.length", path = length, unit = "m", min = 0.0, max = 100.0,
          description = "bump extent along y (as on the plant)")]
    pub bump: BumpMap,
    /// Added to the height reference while the CoG is over the bump, m (Sec. 5.2: 0.04).
    #[fmi(parameter, name = "gait.bump_height_offset", unit = "m", min = -0.3, max = 0.3,
          description = "added to the height reference while the CoG is over the bump (Sec. 5.2: 0.04)")]
    pub bump_height_offset: f64,
    /// Foot force above which a swing leg stops moving down, N (Sec. 5.2).
    #[fmi(parameter, name = "gait.touchdown_force", unit = "N", min = 0.0, max = 1e3, check = checks::positive,
          description = "foot force above which a swing leg stops moving down")]
    pub touchdown_force: f64,
    #[fmi(parameter, name = "geometry.l1", path = l1, unit = "m", min = 0.0, max = 1.0,
          description = "rotating-link length l_1 (blank in Table 1)")]
    #[fmi(parameter, name = "geometry.lis", path = lis, unit = "m", min = 0.0, max = 1.0,
          description = "knee offset l_is (blank in Table 1)")]
    pub geometry: Geometry,
    #[fmi(parameter, name = "pd.kp[{j}]", path = kp, index(j = JOINT_NUMBERS), unit = "A/rad", min = 0.0, max = 1e4,
          description = "proportional gain K_p{j} (joint {j}: 1 rotating link, 2 thigh, 3 shank; Table 2)")]
    #[fmi(parameter, name = "pd.kv[{j}]", path = kv, index(j = JOINT_NUMBERS), unit = "A.s/rad", min = 0.0,
          max = 1e3, description = "velocity gain K_v{j} (joint {j}: 1 rotating link, 2 thigh, 3 shank; Table 2)")]
    #[fmi(parameter, name = "pd.case_a_scale", path = case_a_scale, unit = "1", min = 0.0, max = 10.0,
          description = "factor on K_p1, K_v1 of legs II, IV, VI (Case A: 0.5)")]
    pub pd: PdGains,
    #[fmi(parameter, name = "posture.Ke", path = ke, unit = "N/m", min = 0.0, max = 1e9, check = checks::positive,
          description = "imaginary spring K_e of Eq. (3) (Table 2)")]
    #[fmi(parameter, name = "posture.Ce", path = ce, unit = "N.s/m", min = 0.0, max = 1e9, check = checks::positive,
          description = "imaginary damper C_e of Eq. (3) (Table 2)")]
    #[fmi(parameter, name = "posture.J", path = j, unit = "kg.m2", min = 0.0, max = 100.0, check = checks::positive,
          description = "thigh drive inertia J of Eq. (5) (Table 2)")]
    #[fmi(parameter, name = "posture.c", path = c, unit = "N.m.s/rad", min = 0.0, max = 1e4, check = checks::positive,
          description = "thigh drive damping c of Eq. (5) (Table 2)")]
    #[fmi(parameter, name = "posture.Kt", path = kt, unit = "N.m/A", min = 0.0, max = 100.0, check = checks::positive,
          description = "torque constant K_t of Eq. (5) (Table 2: 6.92; Sec. 5 also uses 1)")]
    #[fmi(parameter, name = "posture.q", path = posture_q, unit = "1", min = 0.0, max = 1e12, check = checks::positive,
          description = "posture LQI weight on the integrated errors, Eq. (14) (Table 2: 1e3)")]
    #[fmi(parameter, name = "posture.r", path = posture_r, unit = "1", min = 0.0, max = 1e12, check = checks::positive,
          description = "posture LQI weight on the inputs, Eq. (14) (Table 2: 1)")]
    #[fmi(parameter, name = "walking.q", path = walking_q, unit = "1", min = 0.0, max = 1e12, check = checks::positive,
          description = "walking LQI weight on the integrated errors, Eq. (14) (Table 2: 1e2)")]
    #[fmi(parameter, name = "walking.r", path = walking_r, unit = "1", min = 0.0, max = 1e12, check = checks::positive,
          description = "walking LQI weight on the inputs, Eq. (14) (Table 2: 1)")]
    #[fmi(parameter, name = "correction.Kc1", path = kc1, unit = "1", min = 0.0, max = 1e3, check = checks::positive,
          description = "reference-correction gain K_c1 of Fig. 13 (Table 2)")]
    #[fmi(parameter, name = "correction.Kc3", path = kc3, unit = "1", min = 0.0, max = 1e3, check = checks::positive,
          description = "reference-correction gain K_c3 of Fig. 13 (Table 2)")]
    pub design: DesignParams,
    /// Gain on the inverse-model feedforward added to Eq. (22)'s PD current (not in the paper;
    /// 0, the default, is the paper's control law; docs/decisions.md "The walk's stated
    /// conditions").
    #[fmi(
        parameter,
        name = "pd.feedforward",
        unit = "1",
        min = 0.0,
        max = 1.0,
        description = "gain on the feedforward (theta_r'' + a theta_r')/b of Eq. (1)'s inverse added to Eq. (22) (not in the paper; 0 = off)"
    )]
    pub feedforward: f64,
    /// Depth below the planned ground the soles' targets are set to, m (not in the paper; 0,
    /// the default, is the paper's gait).
    #[fmi(
        parameter,
        name = "gait.landing_preload",
        unit = "m",
        min = 0.0,
        max = 0.02,
        description = "soles aim this far below the ground at the end of their descent and in support (not in the paper; 0 = off)"
    )]
    pub landing_preload: f64,
}

/// Joint numbers as the paper's gains carry them (K_p1 is the rotating link's).
const JOINT_NUMBERS: [&str; 3] = ["1", "2", "3"];

impl Default for ControllerParams {
    fn default() -> Self {
        Self {
            period: 0.01,
            mode: Mode::Pd,
            rate_filter: 0.02,
            current_limit: 10.0,
            gait: GaitParams::default(),
            height_offset: 0.0,
            bump: BumpMap { enabled: false, start_y: 0.425, length: 0.7 },
            bump_height_offset: 0.04,
            touchdown_force: 20.0,
            geometry: Geometry::default(),
            pd: PdGains { kp: KP, kv: KV, case_a_scale: 1.0 },
            design: DesignParams::default(),
            feedforward: 0.0,
            landing_preload: 0.0,
        }
    }
}
