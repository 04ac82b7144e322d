//! The two LQI designs of Sec. 4: the posture model (Eq. 2-8) and the walking-directional
//! model (Eq. 9-10), each augmented to a Type-1 servo (Eq. 11-13) and solved for the gain of
//! Eq. (14)-(16). See `docs/decisions.md` for how the errata were resolved.
//!
//! State orders (also in the design JSON):
//! - posture: x_g = [e_z, e_pitch, e_roll, θ̇_a2, θ_a2, θ̇_b2, θ_b2, θ̇_c2, θ_c2, z, θ_p, θ_r,
//!   ż, θ̇_p, θ̇_r] for the support legs (a, b, c) in the order of the support set;
//! - walking: x_g = [e_x, e_y, e_yaw, x, y, θ_z, ẋ, ẏ, θ̇_z]. The inputs are
//!   u = [τ_a1, τ_b1, τ_c1, F_axy, F_bxy, F_cxy].

use hexapod_model::gait::SUPPORT_SETS;
use hexapod_model::params::{
    Geometry, I_PITCH, I_ROLL, I_YAW, SHOULDER_X, SHOULDER_Y, TOTAL_MASS, is_front, is_middle, side,
};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::DesignParams;
use crate::lqr;

/// Names of the posture states, in order.
pub const POSTURE_STATES: [&str; 15] = [
    "e_z",
    "e_pitch",
    "e_roll",
    "thigh_rate[a]",
    "thigh[a]",
    "thigh_rate[b]",
    "thigh[b]",
    "thigh_rate[c]",
    "thigh[c]",
    "z",
    "pitch",
    "roll",
    "z_rate",
    "pitch_rate",
    "roll_rate",
];
/// Names of the walking states, in order.
pub const WALKING_STATES: [&str; 9] = ["e_x", "e_y", "e_yaw", "x", "y", "yaw", "x_rate", "y_rate", "yaw_rate"];
/// Names of the walking inputs, in order.
pub const WALKING_INPUTS: [&str; 6] = ["tau[a]", "tau[b]", "tau[c]", "force_xy[a]", "force_xy[b]", "force_xy[c]"];

/// Where the named state is in `names` (a compile error when it is not there).
const fn position(names: &[&str], name: &str) -> usize {
    let mut i = 0;
    while i < names.len() {
        if names[i].len() == name.len() {
            let (a, b) = (names[i].as_bytes(), name.as_bytes());
            let mut k = 0;
            while k < a.len() && a[k] == b[k] {
                k += 1;
            }
            if k == a.len() {
                return i;
            }
        }
        i += 1;
    }
    panic!("no such state")
}

/// Offsets into the posture x_g of [`POSTURE_STATES`]: the integrated errors, leg a's thigh
/// rate and angle (leg k's are [`posture_layout::LEG`]·k further on), the body's (z, pitch, roll)
/// and their rates; each block in the order (z, pitch, roll) or (a, b, c).
pub mod posture_layout {
    use super::{POSTURE_STATES, position};
    pub const ERROR: usize = position(&POSTURE_STATES, "e_z");
    pub const THIGH_RATE: usize = position(&POSTURE_STATES, "thigh_rate[a]");
    pub const THIGH: usize = position(&POSTURE_STATES, "thigh[a]");
    pub const LEG: usize = position(&POSTURE_STATES, "thigh[b]") - THIGH;
    pub const BODY: usize = position(&POSTURE_STATES, "z");
    pub const BODY_RATE: usize = position(&POSTURE_STATES, "z_rate");
    /// Where the model state x_p of Eq. (7) starts (after the errors e).
    pub const MODEL: usize = THIGH_RATE;
}

/// Offsets into the walking x_g of [`WALKING_STATES`] (integrated errors, positions, rates;
/// each in the order x, y, yaw) and into its u of [`WALKING_INPUTS`] (τ_i1, then F_ixy; each
/// in the order a, b, c of the support set).
pub mod walking_layout {
    use super::{WALKING_INPUTS, WALKING_STATES, position};
    pub const ERROR: usize = position(&WALKING_STATES, "e_x");
    pub const POSITION: usize = position(&WALKING_STATES, "x");
    pub const RATE: usize = position(&WALKING_STATES, "x_rate");
    pub const TORQUE: usize = position(&WALKING_INPUTS, "tau[a]");
    pub const FORCE: usize = position(&WALKING_INPUTS, "force_xy[a]");
    /// Where the model state x_d of Eq. (10) starts (after the errors e).
    pub const MODEL: usize = POSITION;
}

/// An augmented LQI design (Eq. 13-16).
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct Lqi {
    pub name: String,
    /// Support set, 1 = (I, IV, V), 2 = (II, III, VI).
    pub support_set: usize,
    /// The support legs, numbered from 1.
    pub legs: [usize; 3],
    #[serde(serialize_with = "rows")]
    #[serde(rename = "A")]
    pub a: DMatrix<f64>,
    #[serde(serialize_with = "rows", rename = "B")]
    pub b: DMatrix<f64>,
    #[serde(serialize_with = "rows", rename = "C")]
    pub c: DMatrix<f64>,
    #[serde(serialize_with = "rows", rename = "Q")]
    pub q: DMatrix<f64>,
    #[serde(serialize_with = "rows", rename = "R")]
    pub r: DMatrix<f64>,
    #[serde(serialize_with = "rows", rename = "P")]
    pub p: DMatrix<f64>,
    #[serde(serialize_with = "rows", rename = "F")]
    pub f: DMatrix<f64>,
    #[serde(serialize_with = "rows", rename = "F_e")]
    pub f_e: DMatrix<f64>,
    #[serde(serialize_with = "rows", rename = "F_x")]
    pub f_x: DMatrix<f64>,
    pub eigenvalues: Vec<(f64, f64)>,
    pub riccati_residual: f64,
}

impl Lqi {
    /// Eq. (15): the optimal input u = −F x_g = −[F_e F_x] [e; x] for the augmented state x_g.
    pub fn input(&self, x_g: &DVector<f64>) -> DVector<f64> {
        -(&self.f * x_g)
    }
}

fn rows<S: serde::Serializer>(m: &DMatrix<f64>, s: S) -> Result<S::Ok, S::Error> {
    let rows: Vec<Vec<f64>> = (0..m.nrows()).map(|i| m.row(i).iter().copied().collect()).collect();
    rows.serialize(s)
}

/// Eq. (12)-(13): x_g = [e; x], A_g = [[0, −C], [0, A]], B_g = [0; B]; then Eq. (14)-(16).
fn augment_and_solve(
    name: String,
    support_set: usize,
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    q_error: f64,
    r_weight: f64,
) -> Result<Lqi, String> {
    let (n, m, p) = (a.nrows(), b.ncols(), c.nrows());
    let ng = n + p;
    let mut ag = DMatrix::zeros(ng, ng);
    ag.view_mut((0, p), (p, n)).copy_from(&(-c));
    ag.view_mut((p, p), (n, n)).copy_from(a);
    let mut bg = DMatrix::zeros(ng, m);
    bg.view_mut((p, 0), (n, m)).copy_from(b);
    let mut cg = DMatrix::zeros(p, ng);
    cg.view_mut((0, p), (p, n)).copy_from(c);
    let mut q = DMatrix::zeros(ng, ng);
    for i in 0..p {
        q[(i, i)] = q_error;
    }
    let r = DMatrix::identity(m, m) * r_weight;
    let sol = lqr::solve(&ag, &bg, &q, &r).map_err(|e| format!("{name}: {e}"))?;
    let f_e = sol.f.columns(0, p).into_owned();
    let f_x = sol.f.columns(p, n).into_owned();
    let legs = SUPPORT_SETS[support_set - 1].map(|l| l + 1);
    Ok(Lqi {
        name,
        support_set,
        legs,
        a: ag,
        b: bg,
        c: cg,
        q,
        r,
        p: sol.p,
        f: sol.f,
        f_e,
        f_x,
        eigenvalues: sol.eigenvalues,
        riccati_residual: sol.residual,
    })
}

/// The posture model of Eq. (7) for a support set (1 or 2), with the thigh drive of
/// Eq. (5)-(6) and the impedance of Eq. (4). Per-leg states are [θ̇_i2, θ_i2] (erratum 1),
/// the body states (z, θ_p, θ_r) then their rates (erratum 2); l_t ≈ l_2 (erratum 8).
pub fn posture_model(support_set: usize, d: &DesignParams, g: &Geometry) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    use posture_layout::{BODY, BODY_RATE, LEG, MODEL, THIGH, THIGH_RATE};
    let lt = g.l2;
    // Eq. (6): a_1 = (c + C_e l_t²)/J, a_0 = K_e l_t²/J, b = K_t/J.
    let a1 = (d.c + d.ce * lt * lt) / d.j;
    let a0 = d.ke * lt * lt / d.j;
    let b = d.kt / d.j;
    // Offsets into x_p: the layout of x_g less the errors.
    let n = POSTURE_STATES.len() - MODEL;
    let (body, body_rate) = (BODY - MODEL, BODY_RATE - MODEL);
    let mut a = DMatrix::zeros(n, n);
    let mut bm = DMatrix::zeros(n, 3);
    for (k, &leg) in SUPPORT_SETS[support_set - 1].iter().enumerate() {
        let (rate, angle) = (THIGH_RATE - MODEL + LEG * k, THIGH - MODEL + LEG * k);
        // A_pi of Eq. (7).
        a[(rate, rate)] = -a1;
        a[(rate, angle)] = -a0;
        a[(angle, rate)] = 1.0;
        bm[(rate, k)] = b;
        // A_p8i: the leg's impedance force (Eq. 4) accelerates height, pitch (y_i) and
        // roll (x_i) through Eq. (2).
        let (x, y) = (SHOULDER_X[leg], SHOULDER_Y[leg]);
        let rows = [(body_rate, 1.0 / TOTAL_MASS), (body_rate + 1, y / I_PITCH), (body_rate + 2, x / I_ROLL)];
        for (row, gain) in rows {
            a[(row, rate)] = d.ce * lt * gain;
            a[(row, angle)] = d.ke * lt * gain;
        }
    }
    // A_p75 = I: the body positions integrate their rates.
    for i in 0..3 {
        a[(body + i, body_rate + i)] = 1.0;
    }
    let mut c = DMatrix::zeros(3, n);
    for i in 0..3 {
        c[(i, body + i)] = 1.0;
    }
    (a, bm, c)
}

/// Rotating angles at which Sec. 4.2 fixes B_d: front 15°, middle ±5°, rear −15°.
pub fn fixed_rotating_angle(leg: usize, middle: f64) -> f64 {
    if is_front(leg) {
        15f64.to_radians()
    } else if is_middle(leg) {
        middle
    } else {
        -(15f64.to_radians())
    }
}

/// Unit directions on the body of a support leg's forces (Eq. 9): F_i1 acts along the
/// leg's forward tangent t_i, F_ixy along d_i (≈ +x for every leg, as Eq. 9 prints it).
pub fn force_directions(leg: usize, theta1: f64) -> ([f64; 2], [f64; 2]) {
    let s = side(leg);
    let (sn, cs) = theta1.sin_cos();
    ([-s * sn, cs], [cs, s * sn])
}

/// The walking-directional model of Eq. (9)-(10) for a support set, with the middle leg's
/// rotating angle `middle` (rad, ±5°). B_d's upper block is zero (erratum 6); the yaw row
/// uses the signed moment r_i × F (erratum 7); τ_i1 = l_1 F_i1 with l_1 the rotating link.
pub fn walking_model(support_set: usize, middle: f64, g: &Geometry) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    use walking_layout::{FORCE, MODEL, POSITION, RATE, TORQUE};
    // Offsets into x_d: the layout of x_g less the errors.
    let n = WALKING_STATES.len() - MODEL;
    let (position, rate) = (POSITION - MODEL, RATE - MODEL);
    let mut a = DMatrix::zeros(n, n);
    for i in 0..3 {
        a[(position + i, rate + i)] = 1.0;
    }
    let mut b = DMatrix::zeros(n, WALKING_INPUTS.len());
    let (x, y, yaw) = (rate, rate + 1, rate + 2);
    for (k, &leg) in SUPPORT_SETS[support_set - 1].iter().enumerate() {
        let (t, dxy) = force_directions(leg, fixed_rotating_angle(leg, middle));
        let (rx, ry) = (SHOULDER_X[leg], SHOULDER_Y[leg]);
        // B_d21: τ_i1 / l_1 along t_i.
        b[(x, TORQUE + k)] = t[0] / (g.l1 * TOTAL_MASS);
        b[(y, TORQUE + k)] = t[1] / (g.l1 * TOTAL_MASS);
        b[(yaw, TORQUE + k)] = (rx * t[1] - ry * t[0]) / (g.l1 * I_YAW);
        // B_d22: F_ixy along d_i.
        b[(x, FORCE + k)] = dxy[0] / TOTAL_MASS;
        b[(y, FORCE + k)] = dxy[1] / TOTAL_MASS;
        b[(yaw, FORCE + k)] = (rx * dxy[1] - ry * dxy[0]) / I_YAW;
    }
    let mut c = DMatrix::zeros(3, n);
    for i in 0..3 {
        c[(i, position + i)] = 1.0;
    }
    (a, b, c)
}

/// The posture LQI of a support set.
pub fn posture(support_set: usize, d: &DesignParams, g: &Geometry) -> Result<Lqi, String> {
    let (a, b, c) = posture_model(support_set, d, g);
    let name = format!("posture set {support_set} Kt {}", d.kt);
    augment_and_solve(name, support_set, &a, &b, &c, d.posture_q, d.posture_r)
}

/// The walking-directional LQI of a support set with the middle leg at `middle` rad.
pub fn walking(support_set: usize, middle: f64, d: &DesignParams, g: &Geometry) -> Result<Lqi, String> {
    let (a, b, c) = walking_model(support_set, middle, g);
    let name = format!("walking set {support_set} middle {:+.0} deg", middle.to_degrees());
    augment_and_solve(name, support_set, &a, &b, &c, d.walking_q, d.walking_r)
}

/// The designs the controller runs with: posture per support set, walking per support set
/// and sign of the middle leg's angle (index 0: +5°, 1: −5°).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Designs {
    pub posture: [Lqi; 2],
    pub walking: [[Lqi; 2]; 2],
}

impl Designs {
    /// The walking design for a support set (0-based) whose middle leg stands at the rotating
    /// angle `middle` (rad): B_d fixed at +5° for a non-negative angle, at −5° otherwise
    /// (Sec. 4.2).
    pub fn walking_for(&self, set: usize, middle: f64) -> &Lqi {
        &self.walking[set][if middle >= 0.0 { 0 } else { 1 }]
    }

    pub fn new(d: &DesignParams, g: &Geometry) -> Result<Self, String> {
        let five = 5f64.to_radians();
        Ok(Self {
            posture: [posture(1, d, g)?, posture(2, d, g)?],
            walking: [
                [walking(1, five, d, g)?, walking(1, -five, d, g)?],
                [walking(2, five, d, g)?, walking(2, -five, d, g)?],
            ],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(l: &Lqi) {
        assert!(l.riccati_residual <= 1e-9, "{}: residual {}", l.name, l.riccati_residual);
        // Exact property of these designs: the (1,1) block of Eq. (16) is Q_e − F_eᵀ R F_e.
        let p = l.c.nrows();
        let qe = l.q.view((0, 0), (p, p));
        let fr = l.f_e.transpose() * &l.r * &l.f_e;
        let rel = (&fr - qe).norm() / qe.norm();
        assert!(rel < 1e-8, "{}: F_eᵀ R F_e differs from Q_e by {rel}", l.name);
        assert!(l.eigenvalues.iter().all(|e| e.0 < 0.0), "{}: unstable", l.name);
    }

    #[test]
    fn all_designs_are_stable_with_small_residuals() {
        let g = Geometry::default();
        for kt in [6.92, 1.0] {
            let d = DesignParams { kt, ..DesignParams::default() };
            let designs = Designs::new(&d, &g).unwrap();
            designs.posture.iter().for_each(check);
            designs.walking.iter().flatten().for_each(check);
        }
    }

    #[test]
    fn solver_copes_with_a_badly_scaled_posture_design() {
        // The same design in units scaled by 1e-3 (mm, mrad) must give the same gains once
        // scaled back: F' = F T with x = T x', T = 1e-3 I.
        let d = DesignParams { kt: 1.0, ..DesignParams::default() };
        let l = posture(1, &d, &Geometry::default()).unwrap();
        let n = l.a.nrows();
        let t = DMatrix::<f64>::identity(n, n) * 1e-3;
        let t_inv = DMatrix::<f64>::identity(n, n) * 1e3;
        let a2 = &t_inv * &l.a * &t;
        let b2 = &t_inv * &l.b;
        let q2 = t.transpose() * &l.q * &t;
        let s = lqr::solve(&a2, &b2, &q2, &l.r).unwrap();
        let back = &s.f * &t_inv;
        assert!((&back - &l.f).norm() / l.f.norm() < 1e-7);
        let max = l.p.iter().fold(0f64, |m, v| m.max(v.abs()));
        let min = l.p.iter().filter(|v| v.abs() > 0.0).fold(f64::INFINITY, |m, v| m.min(v.abs()));
        eprintln!("posture P entries span {:.1e} .. {:.1e}", min, max);
    }

    #[test]
    fn gains_react_to_parameters() {
        let g = Geometry::default();
        let d = DesignParams::default();
        let base = walking(1, 5f64.to_radians(), &d, &g).unwrap();
        let longer = walking(1, 5f64.to_radians(), &d, &Geometry { l1: 0.25, ..g }).unwrap();
        let change = (&base.f - &longer.f).norm() / base.f.norm();
        assert!(change > 0.1, "l1 0.082 -> 0.25 m changes the walking gain by {change}");
        let soft = posture(1, &DesignParams { ke: 500.0, ..d }, &g).unwrap();
        let p0 = posture(1, &d, &g).unwrap();
        assert!((&soft.f - &p0.f).norm() / p0.f.norm() > 0.01);
    }

    #[test]
    fn walking_signs_match_eq9_as_printed() {
        // Support set (II, III, VI): leg II's τ pushes the body forward and turns it
        // counter-clockwise; its F_xy pushes +x and turns clockwise (Eq. 9).
        let (_, b, _) = walking_model(2, 5f64.to_radians(), &Geometry::default());
        assert!(b[(4, 0)] > 0.0 && b[(5, 0)] > 0.0);
        assert!(b[(3, 3)] > 0.0 && b[(5, 3)] < 0.0);
        // Leg III: −F_31 r_3 cos ψ_3 in the yaw row.
        assert!(b[(5, 1)] < 0.0);
        // Leg VI: +F_6xy r_6 sin ψ_6.
        assert!(b[(5, 5)] > 0.0);
    }
}
