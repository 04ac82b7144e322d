//! Joint rates estimated from the encoder angles (the robot has no rate sensors).

use hexapod_model::params::{JOINTS, LEGS};

/// Backward difference of the sampled angles, smoothed by a first-order low-pass filter.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RateEstimator {
    last: Option<[[f64; JOINTS]; LEGS]>,
    rate: [[f64; JOINTS]; LEGS],
}

impl RateEstimator {
    /// Takes the angles (rad) of a new sample, `period` (s) after the previous one, and
    /// returns the rate estimate (rad/s). `tau` (s) is the filter's time constant (0: none).
    /// The first sample has no predecessor and yields zero rates.
    pub fn update(&mut self, angles: &[[f64; JOINTS]; LEGS], period: f64, tau: f64) -> [[f64; JOINTS]; LEGS] {
        if let Some(last) = self.last {
            // Exact discretisation of the filter for a difference held over the period.
            let alpha = if tau > 0.0 { 1.0 - (-period / tau).exp() } else { 1.0 };
            for leg in 0..LEGS {
                for j in 0..JOINTS {
                    let raw = (angles[leg][j] - last[leg][j]) / period;
                    self.rate[leg][j] += alpha * (raw - self.rate[leg][j]);
                }
            }
        }
        self.last = Some(*angles);
        self.rate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converges_to_a_ramp_rate() {
        let mut e = RateEstimator::default();
        let mut r = [[0.0; JOINTS]; LEGS];
        for k in 0..200 {
            let a = [[0.3 * k as f64 * 0.01; JOINTS]; LEGS];
            r = e.update(&a, 0.01, 0.02);
        }
        assert!((r[3][1] - 0.3).abs() < 1e-9);
    }
}
