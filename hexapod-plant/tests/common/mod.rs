//! Shared by the engines' free-flight tests.

use hexapod_model::params::{JOINTS, LEGS};

/// Joint targets of legs swinging through sinusoids (rad, rad/s) at time t: 0.2 rad about
/// `base` at 2-8.4 rad/s.
pub fn swinging(t: f64, base: &[[f64; JOINTS]; LEGS]) -> [[(f64, f64); JOINTS]; LEGS] {
    std::array::from_fn(|leg| {
        std::array::from_fn(|j| {
            let w = 2.0 + leg as f64 + 0.7 * j as f64;
            let a = 0.2;
            (base[leg][j] + a * (w * t).sin(), a * w * (w * t).cos())
        })
    })
}
