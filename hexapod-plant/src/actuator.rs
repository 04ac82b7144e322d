//! The joint actuators: motor current → joint angle through G(s) = b / (s (s + a)), Eq. (1).
//!
//! The worm gears are self-locking, so the load does not back-drive a joint: the joint angle
//! is the state of Eq. (1) alone, and the physics engine is made to follow it.

use hexapod_model::params::Actuator;

/// State of one actuated joint.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct JointActuator {
    /// Joint angle, rad.
    pub angle: f64,
    /// Joint rate, rad/s.
    pub rate: f64,
}

impl JointActuator {
    /// Eq. (1) as θ̈ = −a θ̇ + b i, advanced exactly over `h` seconds with the current `i`
    /// (A) held constant. The angle stays inside ±`limit` (rad): at a stop the rate is zeroed.
    pub fn advance(&mut self, act: &Actuator, current: f64, h: f64, limit: f64) {
        let (a, b) = (act.a, act.b);
        let e = (-a * h).exp();
        let w_inf = b * current / a;
        let rate = w_inf + (self.rate - w_inf) * e;
        let angle = self.angle + w_inf * h + (self.rate - w_inf) * (1.0 - e) / a;
        if angle > limit {
            self.angle = limit;
            self.rate = 0.0;
        } else if angle < -limit {
            self.angle = -limit;
            self.rate = 0.0;
        } else {
            self.angle = angle;
            self.rate = rate;
        }
    }
}

/// The current equivalent to a load torque `torque` (N m, in the joint's positive direction)
/// on a joint turning at `rate` (rad/s), with the motor's torque constant `kt` (N m/A). A
/// self-locking worm gear is never back-driven: a load slows the joint when it opposes the
/// motion and does nothing otherwise.
pub fn load_current(torque: f64, rate: f64, kt: f64) -> f64 {
    if torque * rate < 0.0 { torque / kt } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexapod_model::params::ACTUATORS;

    #[test]
    fn step_response_matches_the_transfer_function() {
        // θ(t) for a current step I: b I / a (t − (1 − e^{−a t}) / a).
        let act = ACTUATORS[1];
        let mut j = JointActuator::default();
        let (i, h) = (0.2, 1e-3);
        for _ in 0..500 {
            j.advance(&act, i, h, 10.0);
        }
        let t = 0.5;
        let exact = act.b * i / act.a * (t - (1.0 - (-act.a * t).exp()) / act.a);
        assert!((j.angle - exact).abs() < 1e-12, "{} vs {exact}", j.angle);
    }

    #[test]
    fn a_load_only_ever_slows_a_joint() {
        // opposing the motion: the equivalent of torque / K_t
        assert_eq!(load_current(-2.0, 0.1, 4.0), -0.5);
        assert_eq!(load_current(3.0, -0.2, 6.0), 0.5);
        // along the motion, or on a joint at rest: the worm gear is not back-driven
        assert_eq!(load_current(2.0, 0.1, 4.0), 0.0);
        assert_eq!(load_current(2.0, 0.0, 4.0), 0.0);
    }

    #[test]
    fn stops_at_the_limit() {
        let mut j = JointActuator::default();
        for _ in 0..10_000 {
            j.advance(&ACTUATORS[0], 5.0, 1e-3, 0.5);
        }
        assert_eq!(j.angle, 0.5);
        assert_eq!(j.rate, 0.0);
    }
}
