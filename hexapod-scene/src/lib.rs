//! The scene of a run at each of its instants: the body's pose, the pose and end points of
//! every leg link and the four contact points of every sole, in the world frame, computed from
//! the run's own outputs (body position and attitude, the 18 joint angles) through the ONE
//! forward kinematics of hexapod-model ([`hexapod_model::kinematics::link_poses`]) and the
//! body description the plant engines are built from ([`hexapod_model::bodies`]).
//!
//! The renderers (`hexapod_cosim.render`, `hexapod_cosim.rerun`) draw what this crate
//! computes; they transform no point themselves.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use hexapod_model::bodies::{self, POINTS};
use hexapod_model::gait::BodyPose;
use hexapod_model::kinematics::{LegAngles, link_poses};
use hexapod_model::params::{Geometry, JOINTS, LEGS};

pub mod csv;
pub mod npz;

/// The body as drawn, m: along x (across; the shoulders' span 0.21 m plus 30 mm each side),
/// along y (Table 1's length, 666 mm: the shoulders at ±0.285 m plus 48 mm) and z (a 60 mm
/// plate, not in the paper). Table 1's 710 mm width is the whole robot's, legs included
/// (`docs/decisions.md`, "Geometry" and "Scene").
pub const BODY_SIZE: [f64; 3] = [0.27, 0.666, 0.06];

/// How each link is drawn in its own frame: a rod from the frame's origin (its joint) to its
/// end, as the rotation taking +z onto the rod and the rod's length (m), `[leg][joint]`
/// (Rerun's capsules lie along +z).
pub fn link_shapes(g: &Geometry) -> [[(UnitQuaternion<f64>, f64); JOINTS]; LEGS] {
    std::array::from_fn(|leg| {
        let specs = bodies::leg_links(leg, g);
        std::array::from_fn(|j| {
            let rod = specs[j].end - specs[j].joint;
            let turn = UnitQuaternion::rotation_between(&Vector3::z(), &rod)
                .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
            (turn, rod.norm())
        })
    })
}

/// One instant of the scene, world frame (m; rotations body/link → world).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The body frame (origin: the body link's CoG, the plant's `body.x|y|z`).
    pub body: Isometry3<f64>,
    /// Each link's frame (origin: its own joint; orientation: the body's at the zero
    /// configuration, turned by the joints), `[leg][joint]`.
    pub links: [[Isometry3<f64>; JOINTS]; LEGS],
    /// Where each link ends: the next joint, or the sole centre for the shank.
    pub ends: [[Vector3<f64>; JOINTS]; LEGS],
    /// The four contact points of each sole.
    pub soles: [[Vector3<f64>; POINTS]; LEGS],
    /// The corners of the drawn body box ([`BODY_SIZE`]), signs (x, y, z) in binary order
    /// (---, --+, -+-, …).
    pub body_corners: [Vector3<f64>; 8],
}

/// The scene of the robot with its body at `pose` and its joints at `q` (rad).
pub fn frame(g: &Geometry, pose: &BodyPose, q: &[LegAngles; LEGS]) -> Frame {
    let body = Isometry3::from_parts(Translation3::from(pose.position()), UnitQuaternion::from(pose.rotation()));
    let mut links = [[Isometry3::identity(); JOINTS]; LEGS];
    let mut ends = [[Vector3::zeros(); JOINTS]; LEGS];
    let mut soles = [[Vector3::zeros(); POINTS]; LEGS];
    for leg in 0..LEGS {
        let specs = bodies::leg_links(leg, g);
        let poses = link_poses(leg, g, &q[leg]);
        for j in 0..JOINTS {
            links[leg][j] = body * poses[j];
            // A point fixed on link j, given at the zero configuration in the body frame, is
            // at `pose * (p - joint)`: the link frame's origin is its joint.
            ends[leg][j] = (links[leg][j] * nalgebra::Point3::from(specs[j].end - specs[j].joint)).coords;
        }
        for (k, p) in bodies::sole_points(leg, g).iter().enumerate() {
            soles[leg][k] = (links[leg][2] * nalgebra::Point3::from(p - specs[2].joint)).coords;
        }
    }
    let body_corners = std::array::from_fn(|c| {
        let sign = |bit: usize| if c >> bit & 1 == 1 { 0.5 } else { -0.5 };
        let local = Vector3::new(sign(2) * BODY_SIZE[0], sign(1) * BODY_SIZE[1], sign(0) * BODY_SIZE[2]);
        (body * nalgebra::Point3::from(local)).coords
    });
    Frame { body, links, ends, soles, body_corners }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexapod_model::gait::{GaitParams, neutral_angles};
    use hexapod_model::kinematics::foot_position;

    #[test]
    fn the_shank_ends_at_the_sole_the_kinematics_gives_and_the_soles_are_square_around_it() {
        let g = Geometry::default();
        let q = neutral_angles(&GaitParams::default());
        let pose = BodyPose { x: 0.3, y: -1.0, z: 0.3, yaw: 0.4, pitch: 0.02, roll: -0.03 };
        let f = frame(&g, &pose, &q);
        for leg in 0..LEGS {
            let sole = f.body * nalgebra::Point3::from(foot_position(leg, &g, &q[leg]));
            assert!((f.ends[leg][2] - sole.coords).norm() < 1e-12, "leg {leg}");
            let centre = f.soles[leg].iter().sum::<Vector3<f64>>() / POINTS as f64;
            assert!((centre - sole.coords).norm() < 1e-12);
            // consecutive corners 2 sole_half apart
            for k in 0..POINTS {
                let d = (f.soles[leg][k] - f.soles[leg][(k + 1) % POINTS]).norm();
                assert!((d - 2.0 * g.sole_half).abs() < 1e-12);
            }
            // each link's drawn rod, turned by its frame, ends where the link ends
            for (j, (turn, length)) in link_shapes(&g)[leg].iter().enumerate() {
                let tip = f.links[leg][j] * nalgebra::Point3::from(turn * Vector3::new(0.0, 0.0, *length));
                assert!((tip.coords - f.ends[leg][j]).norm() < 1e-12, "leg {leg} joint {j}");
            }
            // the rotating link starts at the shoulder and each link starts where the last ends
            assert!((f.links[leg][1].translation.vector - f.ends[leg][0]).norm() < 1e-12);
            assert!((f.links[leg][2].translation.vector - f.ends[leg][1]).norm() < 1e-12);
        }
    }
}
