//! Stage 3, feedback: the posture LQI of Sec. 4.1 (thigh currents i_ai2, Eq. 15) and the
//! walking-directional LQI of Sec. 4.2 (rotating-link torques τ_i1 and forces F_ixy), both
//! Type-1 servos (Sec. 4.3, Eq. 11-15) on the support legs. Their conversion into reference
//! corrections and the thigh's interference current (Fig. 13) is the next stage,
//! [`crate::correction`].

use hexapod_model::gait::SUPPORT_SETS;
use hexapod_model::params::{Geometry, Joint, LEGS, is_middle};
use nalgebra::DVector;

use crate::DesignParams;
use crate::design::{Designs, POSTURE_STATES, WALKING_STATES, posture_layout, walking_layout};
use crate::estimate::Estimate;
use crate::plan::Plan;

/// What the feedback asks of the legs in one sample (zero for the legs it does not act on).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Command {
    /// Thigh feedback current of the posture control i_ai2, A (support legs).
    pub posture_current: [f64; LEGS],
    /// Rotating-link FB torque τ_i1 (N m) and FB force F_ixy (N) of the walking control.
    pub torque: [f64; LEGS],
    pub force: [f64; LEGS],
    /// The support legs the walking control acted on (mode 3), in the order of the support set.
    pub walking_legs: Option<[usize; 3]>,
}

/// References of the feedback, from the plan.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct References {
    /// Planned thigh angles θ_ri2 (rad) and rates (rad/s) of every leg: the equilibrium of
    /// Eq. (3-b), Δθ_i2eq (0 on even ground at the nominal height).
    pub thigh: [f64; LEGS],
    pub thigh_rate: [f64; LEGS],
    /// Posture references r of Eq. (11): height above the nominal height (m), pitch, roll (rad).
    pub posture: [f64; 3],
    /// Walking references r of Eq. (11): x, y (m), yaw (rad); and their rates.
    pub walking: [f64; 3],
    pub walking_rates: [f64; 3],
}

impl References {
    /// The references of a plan; `nominal_height` (m) is the body height at θ_i2 = 0.
    pub fn of(plan: &Plan, nominal_height: f64) -> Self {
        let body = &plan.gait.body;
        Self {
            thigh: plan.angles.map(|q| q[Joint::Thigh]),
            thigh_rate: plan.angle_rates.map(|q| q[Joint::Thigh]),
            posture: [body.z - nominal_height, body.pitch, body.roll],
            walking: [body.x, body.y, body.yaw],
            walking_rates: plan.walking_rates,
        }
    }
}

/// Runtime state of the LQI feedback.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Feedback {
    designs: Designs,
    design: DesignParams,
    /// Integrated errors e of Eq. (11): posture (z, pitch, roll), walking (x, y, yaw).
    e_posture: [f64; 3],
    e_walking: [f64; 3],
    /// Bounds of the integral actions (anti-windup): the posture integral may ask at most
    /// this current of a thigh (A), the walking integral at most this reference correction
    /// of a rotating link (rad).
    max_integral_current: f64,
    max_integral_correction: f64,
}

/// Eq. (11): ė = r − y, integrated over one sample period.
fn integrate(e: &mut [f64; 3], r: &[f64; 3], y: &[f64; 3], period: f64) {
    for k in 0..3 {
        e[k] += (r[k] - y[k]) * period;
    }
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

impl Feedback {
    pub fn new(design: DesignParams, geometry: Geometry, max_integral_current: f64) -> Result<Self, String> {
        Ok(Self {
            designs: Designs::new(&design, &geometry)?,
            design,
            e_posture: [0.0; 3],
            e_walking: [0.0; 3],
            max_integral_current,
            max_integral_correction: 0.25,
        })
    }

    pub fn designs(&self) -> &Designs {
        &self.designs
    }

    /// One sample, `period` (s) after the previous one: integrates the errors and returns the
    /// feedback for the support set `set` (0-based). `walking` switches the
    /// walking-directional control on (mode 3).
    pub fn update(
        &mut self,
        set: usize,
        walking: bool,
        measured: &Estimate,
        refs: &References,
        period: f64,
    ) -> Command {
        let mut cmd = Command { posture_current: self.posture(set, measured, refs, period), ..Command::default() };
        if walking {
            let (torque, force) = self.walking(set, measured, refs, period);
            cmd.torque = torque;
            cmd.force = force;
            cmd.walking_legs = Some(SUPPORT_SETS[set]);
        }
        cmd
    }

    /// The posture LQI of Sec. 4.1, Eq. (11)-(15): the thigh currents i_ai2 (A) of the
    /// support legs, from x_g = [e; θ̇_a2, θ_a2, …, z, θ_p, θ_r, ż, θ̇_p, θ̇_r].
    fn posture(&mut self, set: usize, measured: &Estimate, refs: &References, period: f64) -> [f64; LEGS] {
        use posture_layout::{BODY, BODY_RATE, ERROR, LEG, THIGH, THIGH_RATE};
        let legs = SUPPORT_SETS[set];
        let design = &self.designs.posture[set];
        integrate(&mut self.e_posture, &refs.posture, &measured.posture, period);
        clamp_integral(&mut self.e_posture, &design.f_e, 0..3, 1.0, self.max_integral_current);
        let mut x_g = DVector::zeros(POSTURE_STATES.len());
        for (k, &leg) in legs.iter().enumerate() {
            x_g[ERROR + k] = self.e_posture[k];
            // Eq. (3-b): the impedance acts on the thigh's deviation from its equilibrium
            // Δθ_i2eq, here the planned angle (non-zero on a bump or off the nominal height).
            x_g[THIGH_RATE + LEG * k] = measured.joint_rates[leg][Joint::Thigh] - refs.thigh_rate[leg];
            x_g[THIGH + LEG * k] = measured.angles[leg][Joint::Thigh] - refs.thigh[leg];
            x_g[BODY + k] = measured.posture[k];
            x_g[BODY_RATE + k] = measured.posture_rates[k];
        }
        let u = design.input(&x_g);
        let mut current = [0.0; LEGS];
        for (k, &leg) in legs.iter().enumerate() {
            current[leg] = u[k];
        }
        current
    }

    /// The walking-directional LQI of Sec. 4.2, Eq. (10)-(15), about the moving reference:
    /// x_g = [e; x − x_r, y − y_r, θ_z − θ_zr, and the rate deviations]. The gait and the PD
    /// control carry the planned motion; the LQI only removes the deviation from it (Sec. 5:
    /// with a ramp reference a Type-1 servo on the absolute position would lag). Returns
    /// τ_i1 (N m) and F_ixy (N) of the support legs.
    fn walking(
        &mut self,
        set: usize,
        measured: &Estimate,
        refs: &References,
        period: f64,
    ) -> ([f64; LEGS], [f64; LEGS]) {
        use walking_layout::{ERROR, FORCE, POSITION, RATE, TORQUE};
        let legs = SUPPORT_SETS[set];
        let middle = legs.iter().copied().find(|&l| is_middle(l)).expect("each tripod has a middle leg");
        let design = self.designs.walking_for(set, measured.angles[middle][Joint::Rotating]);
        integrate(&mut self.e_walking, &refs.walking, &measured.walking, period);
        clamp_integral(&mut self.e_walking, &design.f_e, 0..3, self.design.kc1, self.max_integral_correction);
        let mut x_g = DVector::zeros(WALKING_STATES.len());
        for k in 0..3 {
            x_g[ERROR + k] = self.e_walking[k];
            x_g[POSITION + k] = measured.walking[k] - refs.walking[k];
            x_g[RATE + k] = measured.walking_rates[k] - refs.walking_rates[k];
        }
        let u = design.input(&x_g);
        let (mut torque, mut force) = ([0.0; LEGS], [0.0; LEGS]);
        for (k, &leg) in legs.iter().enumerate() {
            torque[leg] = u[TORQUE + k];
            force[leg] = u[FORCE + k];
        }
        (torque, force)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn posture_feedback_lifts_a_low_body() {
        let mut fb = Feedback::new(DesignParams::default(), Geometry::default(), 10.0).unwrap();
        let measured = Estimate { posture: [-0.01, 0.0, 0.0], ..Estimate::default() };
        let mut cmd = Command::default();
        for _ in 0..100 {
            cmd = fb.update(0, false, &measured, &References::default(), 0.01);
        }
        // The integrated height error drives the support thighs' currents positive (knee
        // down lifts the body); the swing legs get nothing.
        for leg in SUPPORT_SETS[0] {
            assert!(cmd.posture_current[leg] > 0.0, "leg {leg}: {}", cmd.posture_current[leg]);
        }
        for leg in SUPPORT_SETS[1] {
            assert_eq!(cmd.posture_current[leg], 0.0);
        }
        assert_eq!(cmd.walking_legs, None);
    }

    #[test]
    fn walking_feedback_pushes_a_lagging_body_forward() {
        let mut fb = Feedback::new(DesignParams::default(), Geometry::default(), 10.0).unwrap();
        let refs = References { walking: [0.0, 0.05, 0.0], ..References::default() };
        let cmd = fb.update(1, true, &Estimate::default(), &refs, 0.01);
        // Behind the reference: the support legs' rotating links push the body forward.
        let pushed: f64 = SUPPORT_SETS[1].iter().map(|&l| cmd.torque[l]).sum();
        assert!(pushed > 0.0, "rotating-link torques {:?}", cmd.torque);
        assert_eq!(cmd.walking_legs, Some(SUPPORT_SETS[1]));
        for leg in SUPPORT_SETS[0] {
            assert_eq!((cmd.torque[leg], cmd.force[leg]), (0.0, 0.0));
        }
    }
}
