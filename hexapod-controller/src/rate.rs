//! Rates estimated from sampled measurements (the robot has no rate sensors).

/// Backward difference of N sampled signals, smoothed by a first-order low-pass filter.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RateEstimator<const N: usize> {
    /// The previous sample (N values; a Vec because serde has no const-generic arrays).
    last: Option<Vec<f64>>,
    /// The estimate (N values).
    rate: Vec<f64>,
}

impl<const N: usize> Default for RateEstimator<N> {
    fn default() -> Self {
        Self { last: None, rate: vec![0.0; N] }
    }
}

impl<const N: usize> RateEstimator<N> {
    /// Takes the values of a new sample, `period` (s) after the previous one, and returns the
    /// rate estimate (per second). `tau` (s) is the filter's time constant (0: none). The first
    /// sample has no predecessor and yields zero rates.
    pub fn update(&mut self, values: &[f64; N], period: f64, tau: f64) -> [f64; N] {
        match &mut self.last {
            Some(last) => {
                // Exact discretisation of the filter for a difference held over the period.
                let alpha = if tau > 0.0 { 1.0 - (-period / tau).exp() } else { 1.0 };
                for k in 0..N {
                    let raw = (values[k] - last[k]) / period;
                    self.rate[k] += alpha * (raw - self.rate[k]);
                }
                last.copy_from_slice(values);
            }
            None => self.last = Some(values.to_vec()),
        }
        std::array::from_fn(|k| self.rate[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converges_to_a_ramp_rate() {
        let mut e = RateEstimator::<3>::default();
        let mut r = [0.0; 3];
        for k in 0..200 {
            r = e.update(&[0.3 * k as f64 * 0.01, 0.0, -1.0], 0.01, 0.02);
        }
        assert!((r[0] - 0.3).abs() < 1e-9 && r[1] == 0.0 && r[2] == 0.0);
    }
}
