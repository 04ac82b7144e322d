//! Leg kinematics (body frame). See `docs/conventions.md` for the sign conventions:
//!
//! - rotating joint θ_i1 about the vertical axis at the shoulder; positive swings the leg
//!   forward (+y) for every leg (clockwise seen from above for I, III, V, counter-clockwise
//!   for II, IV, VI, as Sec. 4.2 defines);
//! - thigh joint θ_i2 about the horizontal axis normal to the leg plane; positive moves the
//!   knee down, i.e. lifts the body (the body height is zero at θ_i2 = 0, Sec. 4.1.3);
//! - shank joint θ_i3 about the same axis; the shank is vertical when θ_i2 + θ_i3 = 0.

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::params::{Geometry, LEGS, SHOULDER_X, SHOULDER_Y, side};

/// Joint angles of one leg, rad: [rotating, thigh, shank].
pub type LegAngles = [f64; 3];

/// The shoulder of leg `leg` (0-based) in the body frame, m.
pub fn shoulder(leg: usize) -> Vector3<f64> {
    Vector3::new(SHOULDER_X[leg], SHOULDER_Y[leg], 0.0)
}

/// Outward horizontal direction of a leg at θ_i1 = 0.
pub fn outward(leg: usize) -> Vector3<f64> {
    Vector3::new(side(leg), 0.0, 0.0)
}

/// Joint axes of a leg in the body frame at the zero configuration, such that a positive
/// rotation about them is a positive joint angle.
pub fn joint_axes(leg: usize) -> [Unit<Vector3<f64>>; 3] {
    let s = side(leg);
    let rotating = Unit::new_unchecked(Vector3::new(0.0, 0.0, s));
    // z × outward: a positive rotation turns the outward direction downwards.
    let pitch = Unit::new_unchecked(Vector3::new(0.0, s, 0.0));
    [rotating, pitch, pitch]
}

/// Joint points of a leg in the body frame at the zero configuration:
/// [shoulder (rotating axis), thigh axis, knee (shank axis)], and the sole centre.
pub fn zero_points(leg: usize, g: &Geometry) -> ([Vector3<f64>; 3], Vector3<f64>) {
    let u = outward(leg);
    let p1 = shoulder(leg);
    let p2 = p1 + g.l1 * u;
    let p3 = p2 + g.l2 * u - g.lis * Vector3::z();
    let sole = p3 - g.shank_to_sole() * Vector3::z();
    ([p1, p2, p3], sole)
}

/// Poses (body frame) of the three links of a leg at the given angles. Each link frame has
/// its origin at the link's own joint and the body's orientation at the zero configuration.
pub fn link_poses(leg: usize, g: &Geometry, q: &LegAngles) -> [Isometry3<f64>; 3] {
    let (points, _) = zero_points(leg, g);
    let axes = joint_axes(leg);
    let mut poses = [Isometry3::identity(); 3];
    let mut parent = Isometry3::identity();
    let mut parent_origin = Vector3::zeros();
    for j in 0..3 {
        let offset = points[j] - parent_origin;
        let pose =
            parent * Isometry3::from_parts(Translation3::from(offset), UnitQuaternion::from_axis_angle(&axes[j], q[j]));
        poses[j] = pose;
        parent = pose;
        parent_origin = points[j];
    }
    poses
}

/// Sole centre of a leg in the body frame (forward kinematics), m.
pub fn foot_position(leg: usize, g: &Geometry, q: &LegAngles) -> Vector3<f64> {
    let (points, sole) = zero_points(leg, g);
    let poses = link_poses(leg, g, q);
    (poses[2] * Point3::from(sole - points[2])).coords
}

/// Why inverse kinematics failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkError {
    /// The sole target is farther than the thigh plus shank can reach.
    OutOfReach,
}

/// Inverse kinematics: joint angles that put the sole centre of `leg` at `target` (body
/// frame, m). The knee is kept above the line from the thigh axis to the sole (the robot's
/// configuration); when the target lies directly below the knee at θ_i2 = 0 the shank is
/// vertical (θ_i3 = −θ_i2), as Sec. 2 asks of the walking trajectory.
pub fn inverse(leg: usize, g: &Geometry, target: &Vector3<f64>) -> Result<LegAngles, IkError> {
    let s = side(leg);
    let d = target - shoulder(leg);
    // Horizontal: the outward direction u = (s cos θ1, sin θ1).
    let theta1 = d.y.atan2(s * d.x);
    let rho = (d.x * d.x + d.y * d.y).sqrt();
    // Planar problem in the leg plane: r outward from the thigh axis, z up.
    let r = rho - g.l1;
    let z = d.z;
    let lt = (g.l2 * g.l2 + g.lis * g.lis).sqrt();
    let beta = g.lis.atan2(g.l2);
    let ls = g.shank_to_sole();
    let dist = (r * r + z * z).sqrt();
    if dist > lt + ls || dist < (lt - ls).abs() {
        return Err(IkError::OutOfReach);
    }
    // Downward angle of the target seen from the thigh axis.
    let psi_f = (-z).atan2(r);
    let gamma = ((lt * lt + dist * dist - ls * ls) / (2.0 * lt * dist)).clamp(-1.0, 1.0).acos();
    let alpha = psi_f - gamma;
    let theta2 = alpha - beta;
    // Knee position in the leg plane, then the shank's absolute angle φ = θ2 + θ3.
    let kr = lt * alpha.cos();
    let kz = -lt * alpha.sin();
    let phi = (-(r - kr)).atan2(-(z - kz));
    Ok([theta1, theta2, phi - theta2])
}

/// Like [`inverse`], but a target out of reach is moved radially (in the leg plane, seen from
/// the thigh axis) onto the nearest reachable distance: the leg stretches or folds as far as
/// it can. Returns the angles and whether the target had to be moved.
pub fn inverse_clamped(leg: usize, g: &Geometry, target: &Vector3<f64>) -> (LegAngles, bool) {
    if let Ok(q) = inverse(leg, g, target) {
        return (q, false);
    }
    let s = side(leg);
    let d = target - shoulder(leg);
    let rho = (d.x * d.x + d.y * d.y).sqrt();
    let (r, z) = (rho - g.l1, d.z);
    let dist = (r * r + z * z).sqrt().max(1e-12);
    let lt = (g.l2 * g.l2 + g.lis * g.lis).sqrt();
    let ls = g.shank_to_sole();
    let reach = dist.clamp((lt - ls).abs() + 1e-9, lt + ls - 1e-9);
    let (r2, z2) = (r * reach / dist, z * reach / dist);
    let theta1 = d.y.atan2(s * d.x);
    let rho2 = r2 + g.l1;
    let u = Vector3::new(s * theta1.cos(), theta1.sin(), 0.0);
    let moved = shoulder(leg) + rho2 * u + Vector3::new(0.0, 0.0, z2);
    let q = inverse(leg, g, &moved).expect("a target moved into reach is reachable");
    (q, true)
}

/// All six legs' sole centres in the body frame at the given angles.
pub fn feet_positions(g: &Geometry, q: &[LegAngles; LEGS]) -> [Vector3<f64>; LEGS] {
    std::array::from_fn(|i| foot_position(i, g, &q[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_configuration_puts_the_sole_below_the_knee() {
        let g = Geometry::default();
        for leg in 0..LEGS {
            let p = foot_position(leg, &g, &[0.0; 3]);
            let s = side(leg);
            assert!((p.x - (SHOULDER_X[leg] + s * (g.l1 + g.l2))).abs() < 1e-12);
            assert!((p.y - SHOULDER_Y[leg]).abs() < 1e-12);
            assert!((p.z + g.nominal_height()).abs() < 1e-12);
        }
    }

    #[test]
    fn positive_angles_move_forward_and_lift_the_body() {
        let g = Geometry::default();
        for leg in 0..LEGS {
            let p0 = foot_position(leg, &g, &[0.0; 3]);
            let fwd = foot_position(leg, &g, &[0.1, 0.0, 0.0]);
            assert!(fwd.y > p0.y, "leg {leg}: θ1 > 0 must move the foot forward");
            let down = foot_position(leg, &g, &[0.0, 0.1, -0.1]);
            assert!(down.z < p0.z, "leg {leg}: θ2 > 0 must move the foot down");
        }
    }

    #[test]
    fn inverse_inverts_forward() {
        let g = Geometry { lis: 0.03, ..Geometry::default() };
        for leg in 0..LEGS {
            for q in [[0.0, 0.0, 0.0], [0.2, 0.1, -0.05], [-0.3, -0.2, 0.3], [0.25, 0.3, -0.4]] {
                let p = foot_position(leg, &g, &q);
                let q2 = inverse(leg, &g, &p).unwrap();
                for j in 0..3 {
                    assert!((q[j] - q2[j]).abs() < 1e-9, "leg {leg} q {q:?} got {q2:?}");
                }
            }
        }
    }

    #[test]
    fn a_clamped_target_stretches_the_leg() {
        let g = Geometry::default();
        let far = Vector3::new(-0.105 - 0.7, 0.285, -0.3);
        let (q, clamped) = inverse_clamped(0, &g, &far);
        assert!(clamped);
        let p = foot_position(0, &g, &q);
        let reach = g.l2 + g.shank_to_sole();
        let from_thigh = p - (shoulder(0) + g.l1 * Vector3::new(-1.0, 0.0, 0.0));
        assert!((from_thigh.norm() - reach).abs() < 1e-6);
    }

    #[test]
    fn unreachable_target_is_an_error() {
        let g = Geometry::default();
        assert_eq!(inverse(0, &g, &Vector3::new(-2.0, 0.0, -0.3)), Err(IkError::OutOfReach));
    }
}
