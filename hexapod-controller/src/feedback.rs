//! The feedback of modes 2 and 3: the posture LQI (Eq. 15, thigh currents i_ai2) and the
//! walking-directional LQI (τ_i1, F_ixy), and their conversion for one support leg (Fig. 13):
//! τ_i1 and F_ixy become corrections of the rotating- and shank-link references through K_c1,
//! K_c3 and J_12 (Eq. 21), and F_ixy's thigh share J_11 F_ixy (Eq. 19) reaches the thigh as a
//! current through K_t: the interference that the posture control rejects.

use hexapod_model::gait::SUPPORT_SETS;
use hexapod_model::params::{Geometry, JOINTS, LEGS, side};
use nalgebra::DVector;

use crate::design::{Designs, Lqi};
use crate::rate::RateEstimator;
use crate::{DesignParams, Inputs};

/// What the feedback asks of the legs in one sample.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Command {
    /// Thigh feedback current of the posture control i_ai2, A (support legs).
    pub posture_current: [f64; LEGS],
    /// Rotating-link FB torque τ_i1 (N m) and FB force F_ixy (N) of the walking control.
    pub torque: [f64; LEGS],
    pub force: [f64; LEGS],
    /// Reference corrections (rad) of the rotating and shank links, and the thigh current of
    /// the walking control's interference (A).
    pub rotating_correction: [f64; LEGS],
    pub shank_correction: [f64; LEGS],
    pub interference_current: [f64; LEGS],
}

/// Body references of the feedback: height deviation from nominal, pitch, roll (posture);
/// x, y, yaw and their rates (walking).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct References {
    /// Planned thigh angles θ_ri2 (rad) and rates (rad/s) of every leg: the equilibrium of
    /// Eq. (3-b), Δθ_i2eq (0 on even ground at the nominal height).
    pub thigh: [f64; LEGS],
    pub thigh_rate: [f64; LEGS],
    pub posture: [f64; 3],
    pub walking: [f64; 3],
    pub walking_rates: [f64; 3],
}

/// Runtime state of the LQI feedback.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Feedback {
    designs: Designs,
    design: DesignParams,
    geometry: Geometry,
    /// Integrated errors e of Eq. (11): posture (z, pitch, roll), walking (x, y, yaw).
    e_posture: [f64; 3],
    e_walking: [f64; 3],
    /// Rates of (height, pitch, roll, x, y, yaw).
    body_rates: RateEstimator<6>,
    /// Bounds of the integral actions (anti-windup): the posture integral may ask at most
    /// this current of a thigh (A), the walking integral at most this reference correction
    /// of a rotating link (rad).
    max_integral_current: f64,
    max_integral_correction: f64,
}

/// Scales the integrated error `e` back so that no component of `gain · e` exceeds `bound`:
/// a clamping anti-windup that keeps the direction of the integral action.
fn clamp_integral(
    e: &mut [f64; 3],
    gain: &nalgebra::DMatrix<f64>,
    rows: std::ops::Range<usize>,
    scale: f64,
    bound: f64,
) {
    let action = gain * nalgebra::DVector::from_row_slice(e);
    let worst = rows.map(|r| (action[r] * scale).abs()).fold(0.0, f64::max);
    if worst > bound {
        let k = bound / worst;
        e.iter_mut().for_each(|v| *v *= k);
    }
}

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

impl Feedback {
    pub fn new(design: DesignParams, geometry: Geometry, max_integral_current: f64) -> Result<Self, String> {
        Ok(Self {
            designs: Designs::new(&design, &geometry)?,
            design,
            geometry,
            e_posture: [0.0; 3],
            e_walking: [0.0; 3],
            body_rates: RateEstimator::default(),
            max_integral_current,
            max_integral_correction: 0.25,
        })
    }

    pub fn designs(&self) -> &Designs {
        &self.designs
    }

    /// The walking design for a support set (0-based): by the sign of its middle leg's
    /// rotating angle (Sec. 4.2: ±5°).
    fn walking_design(&self, set: usize, angles: &[[f64; JOINTS]; LEGS]) -> &Lqi {
        let middle =
            SUPPORT_SETS[set].iter().copied().find(|&l| l == 2 || l == 3).expect("each tripod has a middle leg");
        &self.designs.walking[set][if angles[middle][0] >= 0.0 { 0 } else { 1 }]
    }

    /// One sample: integrates the errors and returns the feedback for the support set `set`
    /// (0-based). `walking` switches the walking-directional control on (mode 3).
    #[allow(clippy::too_many_arguments)] // one argument per signal of Fig. 12; issue 11 §3 splits the stages
    pub fn update(
        &mut self,
        set: usize,
        walking: bool,
        inputs: &Inputs,
        joint_rates: &[[f64; JOINTS]; LEGS],
        refs: &References,
        period: f64,
        rate_filter: f64,
    ) -> Command {
        let z = inputs.height - self.geometry.nominal_height();
        let body = [z, inputs.pitch, inputs.roll, inputs.x, inputs.y, inputs.yaw];
        let rates = self.body_rates.update(&body, period, rate_filter);
        let legs = SUPPORT_SETS[set];
        let mut cmd = Command::default();

        // Posture, Eq. (11)-(15): x_g = [e; θ̇_a2, θ_a2, …, z, θ_p, θ_r, ż, θ̇_p, θ̇_r].
        for k in 0..3 {
            self.e_posture[k] += (refs.posture[k] - body[k]) * period;
        }
        let f_e = &self.designs.posture[set].f_e;
        clamp_integral(&mut self.e_posture, f_e, 0..3, 1.0, self.max_integral_current);
        let mut xp = DVector::zeros(15);
        for k in 0..3 {
            xp[k] = self.e_posture[k];
            // Eq. (3-b): the impedance acts on the thigh's deviation from its equilibrium
            // Δθ_i2eq, here the planned angle (non-zero on a bump or off the nominal height).
            xp[3 + 2 * k] = joint_rates[legs[k]][1] - refs.thigh_rate[legs[k]];
            xp[4 + 2 * k] = inputs.angle[legs[k]][1] - refs.thigh[legs[k]];
            xp[9 + k] = body[k];
            xp[12 + k] = rates[k];
        }
        let up = -(&self.designs.posture[set].f * xp);
        for k in 0..3 {
            cmd.posture_current[legs[k]] = up[k];
        }

        if walking {
            // Walking, Eq. (10)-(15), about the moving reference: x_g = [e; x − x_r, y − y_r,
            // θ_z − θ_zr, and the rate deviations]. The gait and the PD control carry the
            // planned motion; the LQI only removes the deviation from it (Sec. 5: with a ramp
            // reference a Type-1 servo on the absolute position would lag).
            for k in 0..3 {
                self.e_walking[k] += (refs.walking[k] - body[3 + k]) * period;
            }
            let f_e = self.walking_design(set, &inputs.angle).f_e.clone();
            clamp_integral(&mut self.e_walking, &f_e, 0..3, self.design.kc1, self.max_integral_correction);
            let mut xd = DVector::zeros(9);
            for k in 0..3 {
                xd[k] = self.e_walking[k];
                xd[3 + k] = body[3 + k] - refs.walking[k];
                xd[6 + k] = rates[3 + k] - refs.walking_rates[k];
            }
            let ud = -(&self.walking_design(set, &inputs.angle).f * xd);
            for k in 0..3 {
                let leg = legs[k];
                let (tau, f) = (ud[k], ud[3 + k]);
                cmd.torque[leg] = tau;
                cmd.force[leg] = f;
                let (j11, j12) = jacobian(&self.geometry, inputs.angle[leg][1], inputs.angle[leg][2]);
                let s = side(leg);
                // Fig. 13. A positive τ_i1 pushes the body along the leg's forward tangent:
                // the support leg must sweep further back, θ_i1 decreases. A positive F_ixy
                // pushes the body towards +x: the sole moves towards the body for a right leg
                // and away from it for a left leg; the shank does that with θ_i3 = −s J_12 F.
                cmd.rotating_correction[leg] = -self.design.kc1 * tau;
                cmd.shank_correction[leg] = -s * self.design.kc3 * j12 * f;
                // Eq. (19): the thigh's share of the same force, as a current through K_t.
                cmd.interference_current[leg] = -s * j11 * f / self.design.kt;
            }
        }
        cmd
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn posture_feedback_lifts_a_low_body() {
        let mut fb = Feedback::new(DesignParams::default(), Geometry::default(), 10.0).unwrap();
        let inputs = Inputs { height: Geometry::default().nominal_height() - 0.01, ..Default::default() };
        let mut cmd = Command::default();
        for _ in 0..100 {
            cmd = fb.update(0, false, &inputs, &[[0.0; 3]; 6], &References::default(), 0.01, 0.02);
        }
        // The integrated height error drives the support thighs' currents positive (knee
        // down lifts the body); the swing legs get nothing.
        for leg in SUPPORT_SETS[0] {
            assert!(cmd.posture_current[leg] > 0.0, "leg {leg}: {}", cmd.posture_current[leg]);
        }
        for leg in SUPPORT_SETS[1] {
            assert_eq!(cmd.posture_current[leg], 0.0);
        }
    }

    #[test]
    fn walking_feedback_pushes_a_lagging_body_forward() {
        let mut fb = Feedback::new(DesignParams::default(), Geometry::default(), 10.0).unwrap();
        let inputs = Inputs::default();
        let refs = References { walking: [0.0, 0.05, 0.0], ..References::default() };
        let cmd = fb.update(1, true, &inputs, &[[0.0; 3]; 6], &refs, 0.01, 0.02);
        // Behind the reference: the support legs' rotating references move back.
        let moved: f64 = SUPPORT_SETS[1].iter().map(|&l| cmd.rotating_correction[l]).sum();
        assert!(moved < 0.0, "rotating corrections {:?}", cmd.rotating_correction);
    }
}
