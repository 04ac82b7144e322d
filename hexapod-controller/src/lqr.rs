//! The continuous-time algebraic Riccati equation of the LQI designs, Eq. (16):
//! P A + Aᵀ P − P B R⁻¹ Bᵀ P + Q = 0.
//!
//! The posture design is badly scaled: its P spans about nine orders of magnitude. So the
//! solver uses the matrix sign function of the Hamiltonian, which needs no eigenvector
//! ordering and is robust for such cases. Newton–Kleinman steps then polish P, each a
//! Lyapunov equation solved exactly through its Kronecker form. The result is accepted only
//! when the relative residual is below 1e-9.

use nalgebra::{DMatrix, DVector};

/// A solved LQ design.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Lqr {
    /// Stabilising solution of Eq. (16).
    pub p: DMatrix<f64>,
    /// Gain of Eq. (15): u = −F x, F = R⁻¹ Bᵀ P.
    pub f: DMatrix<f64>,
    /// Relative residual ‖PA + AᵀP − PGP + Q‖ / (‖PA‖ + ‖AᵀP‖ + ‖PGP‖ + ‖Q‖), Frobenius.
    pub residual: f64,
    /// Eigenvalues of A − B F as (re, im).
    pub eigenvalues: Vec<(f64, f64)>,
}

/// Largest accepted relative residual.
pub const MAX_RESIDUAL: f64 = 1e-9;

/// Solves Eq. (16) for (A, B, Q, R) and returns P, F and the closed loop.
pub fn solve(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<Lqr, String> {
    let n = a.nrows();
    if a.ncols() != n || b.nrows() != n || q.shape() != (n, n) || r.shape() != (b.ncols(), b.ncols()) {
        return Err("inconsistent matrix dimensions".into());
    }
    let r_inv = r.clone().try_inverse().ok_or("R is singular")?;
    let g = b * &r_inv * b.transpose();
    let mut p = sign_function_solution(a, &g, q)?;
    for _ in 0..20 {
        let before = residual(a, &g, q, &p);
        if before <= 1e-13 {
            break;
        }
        let f = &r_inv * b.transpose() * &p;
        let ac = a - b * &f;
        let rhs = -(q + f.transpose() * r * &f);
        let next = lyapunov(&ac, &rhs)?;
        let next = 0.5 * (&next + next.transpose());
        if residual(a, &g, q, &next) >= before {
            break;
        }
        p = next;
    }
    let res = residual(a, &g, q, &p);
    if res.is_nan() || res > MAX_RESIDUAL {
        return Err(format!("Riccati residual {res:e} exceeds {MAX_RESIDUAL:e}"));
    }
    let f = &r_inv * b.transpose() * &p;
    let ac = a - b * &f;
    let eigenvalues: Vec<(f64, f64)> = ac.complex_eigenvalues().iter().map(|c| (c.re, c.im)).collect();
    if let Some(e) = eigenvalues.iter().find(|e| e.0 >= 0.0) {
        return Err(format!("the closed loop is not stable: eigenvalue {} + {}i", e.0, e.1));
    }
    Ok(Lqr { p, f, residual: res, eigenvalues })
}

/// Relative residual of Eq. (16) with G = B R⁻¹ Bᵀ.
pub fn residual(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, p: &DMatrix<f64>) -> f64 {
    let pa = p * a;
    let atp = a.transpose() * p;
    let pgp = p * g * p;
    let res = &pa + &atp - &pgp + q;
    res.norm() / (pa.norm() + atp.norm() + pgp.norm() + q.norm())
}

/// P from the sign of the Hamiltonian H = [[A, −G], [−Q, −Aᵀ]]: with W = sign(H),
/// [W12; W22 + I] P = −[W11 + I; W21], solved in the least-squares sense.
fn sign_function_solution(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, String> {
    let n = a.nrows();
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let mut z = h;
    let mut converged = false;
    for _ in 0..100 {
        let lu = z.clone().lu();
        // Determinant scaling speeds up convergence; |det|^(1/2n) computed in logs.
        let log_det: f64 = lu.u().diagonal().iter().map(|d| d.abs().ln()).sum();
        let inv = lu
            .try_inverse()
            .ok_or("the Hamiltonian has eigenvalues on the imaginary axis (not stabilisable/detectable)")?;
        let c = (log_det / (2 * n) as f64).exp();
        let next = 0.5 * (&z / c + &inv * c);
        let change = (&next - &z).norm() / next.norm();
        z = next;
        if change < 1e-14 {
            converged = true;
            break;
        }
    }
    if !converged && (&z * &z - DMatrix::identity(2 * n, 2 * n)).norm() > 1e-6 {
        return Err("the sign-function iteration did not converge".into());
    }
    let w11 = z.view((0, 0), (n, n));
    let w12 = z.view((0, n), (n, n));
    let w21 = z.view((n, 0), (n, n));
    let w22 = z.view((n, n), (n, n));
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w12);
    lhs.view_mut((n, 0), (n, n)).copy_from(&(w22 + DMatrix::identity(n, n)));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-(w11 + DMatrix::identity(n, n))));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-w21));
    let p = lhs.svd(true, true).solve(&rhs, 1e-300)?;
    Ok(0.5 * (&p + p.transpose()))
}

/// Solves Acᵀ X + X Ac = C for X through the Kronecker form
/// (I ⊗ Acᵀ + Acᵀ ⊗ I) vec(X) = vec(C).
fn lyapunov(ac: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>, String> {
    let n = ac.nrows();
    let at = ac.transpose();
    let mut k = DMatrix::zeros(n * n, n * n);
    // vec stacks columns: (X A)_{ij} = Σ_l X_il A_lj; (Aᵀ X)_{ij} = Σ_l Aᵀ_il X_lj.
    for j in 0..n {
        for i in 0..n {
            let row = i + j * n;
            for l in 0..n {
                k[(row, i + l * n)] += ac[(l, j)]; // X A
                k[(row, l + j * n)] += at[(i, l)]; // Aᵀ X
            }
        }
    }
    let v = DVector::from_iterator(n * n, c.iter().copied());
    let x = k.lu().solve(&v).ok_or("the Lyapunov equation is singular")?;
    Ok(DMatrix::from_column_slice(n, n, x.as_slice()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_case_is_exact() {
        // a = 1, b = 1, q = 1, r = 1: P = 1 + √2.
        let one = DMatrix::from_element(1, 1, 1.0);
        let s = solve(&one, &one, &one, &one).unwrap();
        assert!((s.p[(0, 0)] - (1.0 + 2f64.sqrt())).abs() < 1e-12);
        assert!(s.eigenvalues[0].0 < 0.0);
    }

    #[test]
    fn double_integrator() {
        // ẍ = u, Q = I, R = 1: P = [[√3, 1], [1, √3]].
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let s = solve(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap();
        let r3 = 3f64.sqrt();
        assert!((s.p - DMatrix::from_row_slice(2, 2, &[r3, 1.0, 1.0, r3])).norm() < 1e-10);
    }

    #[test]
    fn unstabilisable_is_an_error() {
        // An unstable mode that the input cannot reach.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        assert!(solve(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).is_err());
    }
}
