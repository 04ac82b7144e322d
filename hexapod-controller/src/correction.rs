//! Stage 4, corrections: Fig. 13, the transformation of the walking-directional control's
//! inputs for one support leg. τ_i1 and F_ixy become corrections of the rotating- and
//! shank-link references through K_c1, K_c3 and J_12 (Eq. 21); F_ixy's thigh share
//! J_11 F_ixy (Eq. 19) reaches the thigh as a current through K_t: the interference that the
//! posture control rejects. A support leg holds its corrections; a swinging leg's fade out
//! over its swing.

use hexapod_model::gait::{SwingProfile, tripod_of};
use hexapod_model::kinematics::LegAngles;
use hexapod_model::params::{Geometry, Joint, LEGS, side};

use crate::DesignParams;
use crate::feedback::Command;
use crate::plan::Plan;

/// Eq. (17): J_11 and J_12 of a leg at thigh angle θ2 and shank angle θ3. The foot is rigid
/// with the shank in the model (θ_i4 is not modelled, Sec. 2), so its absolute angle is the
/// shank's and its length adds to l_3 (erratum 9).
pub fn jacobian(g: &Geometry, theta2: f64, theta3: f64) -> (f64, f64) {
    let phi = theta2 + theta3;
    let ls = g.shank_to_sole();
    let j11 = -g.l2 * theta2.sin() - g.lis * theta2.cos() - ls * phi.cos();
    let j12 = -ls * phi.cos();
    (j11, j12)
}

/// The Fig. 13 conversion of one sample's walking inputs (zero for the legs they do not act on).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Conversion {
    /// Reference corrections of the rotating and shank links, rad.
    pub rotating: [f64; LEGS],
    pub shank: [f64; LEGS],
    /// The walking control's interference on the thigh, as a current, A.
    pub interference_current: [f64; LEGS],
}

/// Fig. 13 for the support legs the walking control acted on, at the measured angles: the
/// thigh's share of F_ixy of Eq. (19) as a current, and the rotating- and shank-reference
/// corrections (the shank's through J_12 of Eq. 21, with J_22 = 0).
pub fn convert(cmd: &Command, angles: &[LegAngles; LEGS], d: &DesignParams, g: &Geometry) -> Conversion {
    let mut c = Conversion::default();
    for leg in cmd.walking_legs.into_iter().flatten() {
        let (tau, f) = (cmd.torque[leg], cmd.force[leg]);
        let q = &angles[leg];
        let (j11, j12) = jacobian(g, q[Joint::Thigh], q[Joint::Shank]);
        let s = side(leg);
        // A positive τ_i1 pushes the body along the leg's forward tangent: the support leg
        // must sweep further back, θ_i1 decreases. A positive F_ixy pushes the body towards
        // +x: the sole moves towards the body for a right leg and away from it for a left
        // leg; the shank does that with θ_i3 = −s J_12 F (Eq. 21, through K_c3).
        c.rotating[leg] = -d.kc1 * tau;
        c.shank[leg] = -s * d.kc3 * j12 * f;
        // Eq. (19): the thigh's share of the same force, as a current through K_t.
        c.interference_current[leg] = -s * j11 * f / d.kt;
    }
    c
}

/// The joint-angle references after the corrections, and the thighs' interference currents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corrected {
    pub angles: [LegAngles; LEGS],
    pub interference_current: [f64; LEGS],
}

/// The corrections each leg holds.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct Corrections {
    /// Reference corrections (rotating, shank), rad, held per leg.
    held: [[f64; 2]; LEGS],
    /// The corrections a swinging leg had at lift-off, which fade out over the swing.
    at_liftoff: [[f64; 2]; LEGS],
}

impl Corrections {
    /// Applies this sample's conversion to the planned references: a support leg takes the
    /// new corrections, a swinging leg fades those it lifted off with by the swing's
    /// horizontal progress (`swing`).
    pub fn update(&mut self, plan: &Plan, conversion: &Conversion, swing: &SwingProfile) -> Corrected {
        let gait = &plan.gait;
        let mut angles = plan.angles;
        for leg in 0..LEGS {
            let support = tripod_of(leg) == gait.support_set && !gait.swinging[leg];
            if support {
                self.held[leg] = [conversion.rotating[leg], conversion.shank[leg]];
            } else if gait.swinging[leg] {
                if plan.lifted_off[leg] {
                    self.at_liftoff[leg] = self.held[leg];
                }
                let fade = 1.0 - swing.travel(gait.swing_progress[leg]);
                self.held[leg] = self.at_liftoff[leg].map(|c| c * fade);
            }
            let [rotating, shank] = self.held[leg];
            angles[leg][Joint::Rotating] += rotating;
            angles[leg][Joint::Shank] += shank;
        }
        Corrected { angles, interference_current: conversion.interference_current }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexapod_model::gait::SUPPORT_SETS;

    #[test]
    fn jacobian_matches_finite_differences_of_the_kinematics() {
        use hexapod_model::kinematics::foot_position;
        let g = Geometry { lis: 0.02, ..Geometry::default() };
        let q = [0.0, 0.1, -0.05];
        let h = 1e-6;
        // Horizontal outward coordinate of the sole of right leg II (index 1): +x.
        let px = |q: [f64; 3]| foot_position(1, &g, &q).x;
        let d2 = (px([q[0], q[1] + h, q[2]]) - px([q[0], q[1] - h, q[2]])) / (2.0 * h);
        let d3 = (px([q[0], q[1], q[2] + h]) - px([q[0], q[1], q[2] - h])) / (2.0 * h);
        let (j11, j12) = jacobian(&g, q[1], q[2]);
        assert!((d2 - j11).abs() < 1e-6, "{d2} vs {j11}");
        assert!((d3 - j12).abs() < 1e-6, "{d3} vs {j12}");
    }

    #[test]
    fn a_forward_torque_sweeps_the_support_legs_back() {
        let legs = SUPPORT_SETS[1];
        let mut cmd = Command { walking_legs: Some(legs), ..Command::default() };
        for leg in legs {
            cmd.torque[leg] = 1.0;
        }
        let c = convert(&cmd, &[[0.0; 3]; LEGS], &DesignParams::default(), &Geometry::default());
        for leg in 0..LEGS {
            assert_eq!(c.rotating[leg] < 0.0, legs.contains(&leg), "leg {leg}: {}", c.rotating[leg]);
        }
    }

    #[test]
    fn no_walking_inputs_no_conversion() {
        let cmd = Command { torque: [1.0; LEGS], force: [1.0; LEGS], ..Command::default() };
        let c = convert(&cmd, &[[0.0; 3]; LEGS], &DesignParams::default(), &Geometry::default());
        assert_eq!(c, Conversion::default());
    }
}
