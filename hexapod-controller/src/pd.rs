//! PD joint control, Eq. (22).

use hexapod_model::params::JOINTS;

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
    pub fn current(&self, leg: usize, joint: usize, angle_error: f64, rate_error: f64) -> f64 {
        let scale = if joint == 0 && leg % 2 == 1 { self.case_a_scale } else { 1.0 };
        scale * (self.kp[joint] * angle_error + self.kv[joint] * rate_error)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexapod_model::params::{KP, KV};

    #[test]
    fn eq22_and_case_a() {
        let g = PdGains { kp: KP, kv: KV, case_a_scale: 0.5 };
        assert!((g.current(0, 0, 0.1, 0.2) - (26.7 * 0.1 + 0.267 * 0.2)).abs() < 1e-12);
        // Leg II (index 1) is a right leg: its rotating gains are halved, its thigh not.
        assert!((g.current(1, 0, 0.1, 0.0) - 0.5 * 2.67).abs() < 1e-12);
        assert!((g.current(1, 1, 0.1, 0.0) - 3.33).abs() < 1e-12);
        // A positive rate error (reference faster than the joint) adds current: damping.
        assert!(g.current(2, 2, 0.0, 1.0) > 0.0);
    }
}
