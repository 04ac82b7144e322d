//! Stage 1, estimate: what the sensors say about the robot in one sample, and the rates the
//! robot has no sensors for (Sec. 2: encoders, posture sensor, ultrasonic height sensor,
//! laser range finder, foot-force sensors).

use hexapod_model::BodyPose;
use hexapod_model::kinematics::LegAngles;
use hexapod_model::params::{JOINTS, LEGS};

use crate::Inputs;
use crate::rate::RateEstimator;

/// The measured state of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Estimate {
    /// Measured body pose: CoG position (laser range finder; z the ultrasonic height), m;
    /// yaw, pitch, roll (posture sensor), rad.
    pub pose: BodyPose,
    /// Encoder angles θ_ij (rad) and their estimated rates (rad/s).
    pub angles: [LegAngles; LEGS],
    pub joint_rates: [LegAngles; LEGS],
    /// The posture outputs y_p of Eq. (8-b): height above the nominal height (m), pitch,
    /// roll (rad); and their estimated rates.
    pub posture: [f64; 3],
    pub posture_rates: [f64; 3],
    /// The walking outputs y_d of Eq. (10-b): x, y (m), yaw (rad); and their estimated rates.
    pub walking: [f64; 3],
    pub walking_rates: [f64; 3],
    /// Vertical foot forces, N.
    pub foot_force: [f64; LEGS],
}

/// The rate estimators of the joints and of the body's six degrees of freedom.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct Estimator {
    joints: RateEstimator<{ LEGS * JOINTS }>,
    posture: RateEstimator<3>,
    walking: RateEstimator<3>,
}

impl Estimator {
    /// Takes one sample of the inputs, `period` (s) after the previous one; `rate_filter` (s)
    /// is the time constant of the rate filters and `nominal_height` (m) the body height at
    /// θ_i2 = 0 (Sec. 4.1.3: "body height zero").
    pub fn update(&mut self, inputs: &Inputs, period: f64, rate_filter: f64, nominal_height: f64) -> Estimate {
        let i = inputs;
        let flat: [f64; LEGS * JOINTS] = std::array::from_fn(|k| i.angle[k / JOINTS][k % JOINTS]);
        let flat = self.joints.update(&flat, period, rate_filter);
        let joint_rates = std::array::from_fn(|leg| std::array::from_fn(|j| flat[leg * JOINTS + j]));
        let posture = [i.height - nominal_height, i.pitch, i.roll];
        let walking = [i.x, i.y, i.yaw];
        Estimate {
            pose: BodyPose { x: i.x, y: i.y, z: i.height, yaw: i.yaw, pitch: i.pitch, roll: i.roll },
            angles: i.angle,
            joint_rates,
            posture,
            posture_rates: self.posture.update(&posture, period, rate_filter),
            walking,
            walking_rates: self.walking.update(&walking, period, rate_filter),
            foot_force: i.foot_force,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_and_rates_of_two_samples() {
        let mut e = Estimator::default();
        let mut inputs = Inputs { height: 0.3, y: 0.1, ..Inputs::default() };
        let first = e.update(&inputs, 0.01, 0.0, 0.312);
        assert!((first.posture[0] - (0.3 - 0.312)).abs() < 1e-15);
        assert_eq!(first.walking, [0.0, 0.1, 0.0]);
        // The first sample has no predecessor: zero rates.
        assert_eq!(first.walking_rates, [0.0; 3]);
        inputs.y += 0.001;
        inputs.angle[4][2] = 0.002;
        let second = e.update(&inputs, 0.01, 0.0, 0.312);
        assert!((second.walking_rates[1] - 0.1).abs() < 1e-9);
        assert!((second.joint_rates[4][2] - 0.2).abs() < 1e-9);
        assert_eq!(second.posture_rates, [0.0; 3]);
    }
}
