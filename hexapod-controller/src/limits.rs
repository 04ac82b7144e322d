//! Stage 6, limits: what the motor drivers can deliver.

use hexapod_model::params::{JOINTS, LEGS};

/// The currents (A) as the drivers deliver them: each clamped to ±`limit` (A).
pub fn currents(u: &[[f64; JOINTS]; LEGS], limit: f64) -> [[f64; JOINTS]; LEGS] {
    u.map(|leg| leg.map(|u| u.clamp(-limit, limit)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamps_both_ways() {
        let u = [[-12.0, 3.0, 12.0]; LEGS];
        assert_eq!(currents(&u, 10.0), [[-10.0, 3.0, 10.0]; LEGS]);
    }
}
