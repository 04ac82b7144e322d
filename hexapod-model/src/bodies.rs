//! The robot's 19 rigid bodies (Sec. 2: "a total of 19 elements … using revolute joints"):
//! the body and, per leg, the rotating link, the thigh and the shank (with its sole), with
//! their masses, centres of mass and inertias, and the four contact points under each sole.
//!
//! This is the one description of the robot's mass distribution: both plant engines and the
//! MuJoCo model of the benchmark are built from it. The paper gives only the total mass and
//! the body's inertias; the link masses and the rod shape are our choice
//! (`docs/decisions.md`, "Masses and inertias").

use nalgebra::{Matrix3, Point3, Vector3};

use crate::kinematics::{LegAngles, joint_axes, link_poses, zero_points};
use crate::params::{self, Geometry, JOINTS, LEGS};

/// Contact points per sole.
pub const POINTS: usize = 4;
/// Radius of the slender rods that model the leg links, m.
pub const LINK_RADIUS: f64 = 0.02;

/// Mass properties of one rigid body in its own frame.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MassProps {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the body's frame, m.
    pub com: Vector3<f64>,
    /// Principal moments of inertia about the centre of mass, along the frame's axes, kg m².
    pub inertia: Vector3<f64>,
}

impl MassProps {
    /// The inertia tensor about the centre of mass in a frame rotated by `r` from the body's.
    pub fn inertia_in(&self, r: &Matrix3<f64>) -> Matrix3<f64> {
        r * Matrix3::from_diagonal(&self.inertia) * r.transpose()
    }
}

/// One leg link at the zero configuration (all joint angles 0).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LinkSpec {
    /// Its joint's position in the body frame, m (the link frame's origin; the link frame has
    /// the body's orientation at the zero configuration).
    pub joint: Vector3<f64>,
    /// Its joint's axis in the body frame: a positive rotation about it is a positive angle.
    pub axis: Vector3<f64>,
    /// Where the link ends (the next joint, or the sole centre), body frame, m.
    pub end: Vector3<f64>,
    /// Mass properties in the link frame.
    pub mass: MassProps,
}

/// Principal inertia of a slender rod of mass `m` and length `l` along `dir` (a frame axis),
/// about its centre, with radius [`LINK_RADIUS`].
fn rod_inertia(m: f64, l: f64, dir: &Vector3<f64>) -> Vector3<f64> {
    let r = LINK_RADIUS;
    let across = m * (3.0 * r * r + l * l) / 12.0;
    let along = 0.5 * m * r * r;
    dir.map(|d| if d.abs() > 0.5 { along } else { across })
}

/// The body link: the total mass minus the legs, Table 1's pitch and roll inertias, and the
/// largest yaw inertia a rigid body with those two can have (I_p + I_r; Table 1's I_z violates
/// the triangle inequality, `docs/decisions.md`). Its CoM is the body frame's origin.
pub fn body() -> MassProps {
    MassProps {
        mass: params::body_link_mass(),
        com: Vector3::zeros(),
        inertia: Vector3::new(params::I_PITCH, params::I_ROLL, params::I_PITCH + params::I_ROLL),
    }
}

/// A payload carried rigidly on the body (not in the paper; a variable of sweeps and robustness
/// studies): a point mass at (x, y, z) in the body frame, m. Both plant engines add it to the
/// body link; the controller is not told of it (its designs keep Table 1's mass and inertias),
/// so to the controller it is a disturbance, as an unknown load is to the real robot.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Payload {
    /// kg (0: none).
    pub mass: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Payload {
    /// Where it sits, body frame, m.
    pub fn offset(&self) -> Vector3<f64> {
        Vector3::new(self.x, self.y, self.z)
    }

    /// Its mass properties in the body frame (a point mass: no inertia of its own).
    pub fn mass_props(&self) -> MassProps {
        MassProps { mass: self.mass, com: self.offset(), inertia: Vector3::zeros() }
    }
}

/// The three links of a leg (rotating, thigh, shank) at the zero configuration.
pub fn leg_links(leg: usize, g: &Geometry) -> [LinkSpec; JOINTS] {
    let (points, sole) = zero_points(leg, g);
    let axes = joint_axes(leg);
    let ends = [points[1], points[2], sole];
    std::array::from_fn(|j| {
        let span = ends[j] - points[j];
        let m = params::LINK_MASSES[j];
        LinkSpec {
            joint: points[j],
            axis: axes[j].into_inner(),
            end: ends[j],
            mass: MassProps { mass: m, com: 0.5 * span, inertia: rod_inertia(m, span.norm(), &span.normalize()) },
        }
    })
}

/// The four contact points at the corners of a sole, body frame at the zero configuration, m.
pub fn sole_points(leg: usize, g: &Geometry) -> [Vector3<f64>; POINTS] {
    let (_, sole) = zero_points(leg, g);
    let h = g.sole_half;
    [(-h, -h), (h, -h), (h, h), (-h, h)].map(|(dx, dy)| sole + Vector3::new(dx, dy, 0.0))
}

/// A leg's links in motion, in the body frame: what the reduced plant engine needs of each
/// link (pose, angular velocity) and the velocity of any point on it.
#[derive(Debug, Clone, Copy)]
pub struct LegMotion {
    /// Rotation of each link frame relative to the body frame.
    pub rotation: [Matrix3<f64>; JOINTS],
    /// Position of each link's joint, body frame, m.
    pub origin: [Vector3<f64>; JOINTS],
    /// Each joint's axis, body frame.
    pub axis: [Vector3<f64>; JOINTS],
    /// Each joint's rate, rad/s.
    pub rate: [f64; JOINTS],
}

impl LegMotion {
    /// The leg at angles `q` (rad) and rates `qd` (rad/s), from the one forward kinematics
    /// ([`link_poses`]).
    pub fn new(leg: usize, g: &Geometry, q: &LegAngles, qd: &LegAngles) -> Self {
        let poses = link_poses(leg, g, q);
        let zero_axes = joint_axes(leg);
        let rotation = poses.map(|p| *p.rotation.to_rotation_matrix().matrix());
        let mut axis = [Vector3::zeros(); JOINTS];
        for j in 0..JOINTS {
            // The axis of joint j turns with its parent link.
            let parent = if j == 0 { Matrix3::identity() } else { rotation[j - 1] };
            axis[j] = parent * zero_axes[j].into_inner();
        }
        Self { rotation, origin: poses.map(|p| p.translation.vector), axis, rate: *qd }
    }

    /// A point fixed on link `j`, given at the zero configuration in the body frame: its
    /// position now, body frame, m.
    pub fn point(&self, j: usize, zero_joint: &Vector3<f64>, p: &Vector3<f64>) -> Vector3<f64> {
        self.origin[j] + self.rotation[j] * (p - zero_joint)
    }

    /// Angular velocity of link `j` relative to the body, body frame, rad/s.
    pub fn angular_velocity(&self, j: usize) -> Vector3<f64> {
        let mut w = Vector3::zeros();
        for k in 0..=j {
            w += self.axis[k] * self.rate[k];
        }
        w
    }

    /// Velocity relative to the body (body frame, m/s) of the point at `x` (body frame) fixed
    /// on link `j`.
    pub fn point_velocity(&self, j: usize, x: &Vector3<f64>) -> Vector3<f64> {
        let mut v = Vector3::zeros();
        for k in 0..=j {
            v += (self.axis[k] * self.rate[k]).cross(&(x - self.origin[k]));
        }
        v
    }
}

/// Whole-robot mass (kg), CoM (body frame, m) and inertia about the CoM (body frame, kg m²) at
/// the joint angles `q`.
pub fn composite(g: &Geometry, q: &[LegAngles; LEGS]) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let b = body();
    let mut parts = vec![(b.mass, b.com, Matrix3::from_diagonal(&b.inertia))];
    for (leg, q) in q.iter().enumerate() {
        let motion = LegMotion::new(leg, g, q, &[0.0; JOINTS]);
        for (j, link) in leg_links(leg, g).iter().enumerate() {
            let com = motion.point(j, &link.joint, &(link.joint + link.mass.com));
            parts.push((link.mass.mass, com, link.mass.inertia_in(&motion.rotation[j])));
        }
    }
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    let com = parts.iter().map(|p| p.0 * p.1).sum::<Vector3<f64>>() / mass;
    let mut inertia = Matrix3::zeros();
    for (m, c, own) in &parts {
        let d = c - com;
        inertia += own + *m * (d.dot(&d) * Matrix3::identity() - d * d.transpose());
    }
    (mass, com, inertia)
}

/// Lowest contact point of the robot below the body origin at the angles `q`, body frame z, m.
pub fn lowest_point(g: &Geometry, q: &[LegAngles; LEGS]) -> f64 {
    let mut lowest = f64::INFINITY;
    for (leg, q) in q.iter().enumerate() {
        let poses = link_poses(leg, g, q);
        let knee = zero_points(leg, g).0[2];
        for p in sole_points(leg, g) {
            lowest = lowest.min((poses[2] * Point3::from(p - knee)).z);
        }
    }
    lowest
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::foot_position;

    #[test]
    fn the_bodies_add_up_to_the_papers_mass() {
        let (mass, _, inertia) = composite(&Geometry::default(), &[[0.0; JOINTS]; LEGS]);
        assert!((mass - params::TOTAL_MASS).abs() < 1e-12);
        assert!(inertia[(0, 0)] > params::I_PITCH);
    }

    #[test]
    fn point_velocities_are_the_derivative_of_the_kinematics() {
        let g = Geometry { lis: 0.02, ..Geometry::default() };
        let (q, qd) = ([0.2, -0.1, 0.3], [0.7, -0.4, 1.1]);
        for leg in 0..LEGS {
            let (points, sole) = zero_points(leg, &g);
            let m = LegMotion::new(leg, &g, &q, &qd);
            let x = m.point(2, &points[2], &sole);
            assert!((x - foot_position(leg, &g, &q)).norm() < 1e-12);
            let h = 1e-6;
            let qp: LegAngles = std::array::from_fn(|j| q[j] + h * qd[j]);
            let qm: LegAngles = std::array::from_fn(|j| q[j] - h * qd[j]);
            let fd = (foot_position(leg, &g, &qp) - foot_position(leg, &g, &qm)) / (2.0 * h);
            let v = m.point_velocity(2, &x);
            assert!((v - fd).norm() < 1e-8, "leg {leg}: {v} vs {fd}");
        }
    }
}
