//! Stage 5, joint control: the PD control of every joint, Eq. (22), with the feedback
//! currents of the thighs added (Fig. 12: u_i2 = u_PDi2 + i_ai2 + the walking control's
//! interference).

use hexapod_model::kinematics::LegAngles;
use hexapod_model::params::{JOINTS, Joint, LEGS, is_right};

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
    /// References θ_rij (rad) and their rates (rad/s).
    pub angles: &'a [LegAngles; LEGS],
    pub rates: &'a [LegAngles; LEGS],
    /// Feedback current added to each thigh, A.
    pub thigh_current: &'a [f64; LEGS],
}

/// The motor currents (A) before the driver's limit: Eq. (22) for every joint, the thighs
/// with their feedback currents added.
pub fn currents(gains: &PdGains, targets: &JointTargets, measured: &Estimate) -> [[f64; JOINTS]; LEGS] {
    std::array::from_fn(|leg| {
        Joint::ALL.map(|joint| {
            let angle_error = targets.angles[leg][joint] - measured.angles[leg][joint];
            let rate_error = targets.rates[leg][joint] - measured.joint_rates[leg][joint];
            let u = gains.current(leg, joint, angle_error, rate_error);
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
    fn feedback_current_reaches_only_the_thighs() {
        let g = PdGains { kp: KP, kv: KV, case_a_scale: 1.0 };
        let zero = [[0.0; JOINTS]; LEGS];
        let targets = JointTargets { angles: &zero, rates: &zero, thigh_current: &[1.5; LEGS] };
        for leg in currents(&g, &targets, &Estimate::default()) {
            assert_eq!(leg, [0.0, 1.5, 0.0]);
        }
    }
}
