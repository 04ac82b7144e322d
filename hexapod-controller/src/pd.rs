//! Stage 5, joint control: the PD control of every joint, Eq. (22), with the feedback
//! currents of the thighs added (Fig. 12: u_i2 = u_PDi2 + i_ai2 + the walking control's
//! interference).

use hexapod_model::kinematics::LegAngles;
use hexapod_model::params::{ACTUATORS, JOINTS, Joint, LEGS, is_right};

use crate::estimate::Estimate;

/// PD gains per joint (rotating, thigh, shank): K_pj (A/rad), K_vj (A s/rad), Table 2.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PdGains {
    pub kp: [f64; JOINTS],
    pub kv: [f64; JOINTS],
    /// Factor on K_p1 and K_v1 of legs II, IV and VI (Case A of Sec. 5.1: 0.5).
    pub case_a_scale: f64,
}

impl PdGains {
    /// Eq. (22): u_PDij = K_pj (θ_rij − θ_ij) + K_vj (θ̇_rij − θ̇_ij), A. The paper prints
    /// "+ K_vj θ̇_ij", which is negative damping (erratum 12); the velocity term acts on the
    /// rate error instead, so it damps and still follows a moving reference.
    pub fn current(&self, leg: usize, joint: Joint, angle_error: f64, rate_error: f64) -> f64 {
        // Case A scales the rotating links of the right legs.
        let scale = if joint == Joint::Rotating && is_right(leg) { self.case_a_scale } else { 1.0 };
        scale * (self.kp[joint] * angle_error + self.kv[joint] * rate_error)
    }
}

/// What the joint control follows and what it measures, per leg and joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointTargets<'a> {
    /// References θ_rij (rad), their rates (rad/s) and accelerations (rad/s²).
    pub angles: &'a [LegAngles; LEGS],
    pub rates: &'a [LegAngles; LEGS],
    pub accelerations: &'a [LegAngles; LEGS],
    /// Gain on the inverse-model feedforward ([`feedforward`]); 0: Eq. (22) alone.
    pub feedforward: f64,
    /// Feedback current added to each thigh, A.
    pub thigh_current: &'a [f64; LEGS],
}

/// The current that moves joint `joint` of the plant G(s) = b/(s(s + a)) of Eq. (1) along a
/// reference with rate `rate` and acceleration `acceleration`: the model's inverse,
/// i = (θ̈_r + a θ̇_r)/b, A. Not in the paper: Eq. (22) alone lags a ramp by a/(b K_p)
/// (docs/decisions.md, "The walk's stated conditions"); this removes that lag.
pub fn feedforward(joint: Joint, rate: f64, acceleration: f64) -> f64 {
    let act = &ACTUATORS[joint];
    (acceleration + act.a * rate) / act.b
}

/// The motor currents (A) before the driver's limit: Eq. (22) for every joint, the thighs
/// with their feedback currents added, and the feedforward when its gain is not 0.
pub fn currents(gains: &PdGains, targets: &JointTargets, measured: &Estimate) -> [[f64; JOINTS]; LEGS] {
    std::array::from_fn(|leg| {
        Joint::ALL.map(|joint| {
            let angle_error = targets.angles[leg][joint] - measured.angles[leg][joint];
            let rate_error = targets.rates[leg][joint] - measured.joint_rates[leg][joint];
            let mut u = gains.current(leg, joint, angle_error, rate_error);
            if targets.feedforward != 0.0 {
                u += targets.feedforward
                    * feedforward(joint, targets.rates[leg][joint], targets.accelerations[leg][joint]);
            }
            if joint == Joint::Thigh { u + targets.thigh_current[leg] } else { u }
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexapod_model::params::{KP, KV};

    #[test]
    fn eq22_and_case_a() {
        let g = PdGains { kp: KP, kv: KV, case_a_scale: 0.5 };
        assert!((g.current(0, Joint::Rotating, 0.1, 0.2) - (26.7 * 0.1 + 0.267 * 0.2)).abs() < 1e-12);
        // Leg II (index 1) is a right leg: its rotating gains are halved, its thigh not.
        assert!((g.current(1, Joint::Rotating, 0.1, 0.0) - 0.5 * 2.67).abs() < 1e-12);
        assert!((g.current(1, Joint::Thigh, 0.1, 0.0) - 3.33).abs() < 1e-12);
        // A positive rate error (reference faster than the joint) adds current: damping.
        assert!(g.current(2, Joint::Shank, 0.0, 1.0) > 0.0);
    }

    #[test]
    fn the_feedforward_drives_eq1_along_its_reference() {
        // G(s) = b/(s(s + a)): θ̈ + a θ̇ = b i. On the reference θ_r(t) = t² + t the current
        // (θ̈_r + a θ̇_r)/b makes θ follow θ_r exactly (integrated here at a fine step).
        for joint in Joint::ALL {
            let act = ACTUATORS[joint];
            let (mut th, mut w, h) = (0.0f64, 1.0f64, 1e-5);
            for k in 0..100_000 {
                let t = k as f64 * h;
                let i = feedforward(joint, 2.0 * t + 1.0, 2.0);
                let acc = act.b * i - act.a * w;
                th += h * w + 0.5 * h * h * acc;
                w += h * acc;
            }
            assert!((th - 2.0).abs() < 1e-3, "{joint:?}: θ(1 s) = {th}, θ_r = 2");
        }
    }

    #[test]
    fn feedback_current_reaches_only_the_thighs() {
        let g = PdGains { kp: KP, kv: KV, case_a_scale: 1.0 };
        let zero = [[0.0; JOINTS]; LEGS];
        let targets = JointTargets {
            angles: &zero,
            rates: &zero,
            accelerations: &zero,
            feedforward: 1.0,
            thigh_current: &[1.5; LEGS],
        };
        for leg in currents(&g, &targets, &Estimate::default()) {
            assert_eq!(leg, [0.0, 1.5, 0.0]);
        }
    }
}
