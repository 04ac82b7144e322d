//! What a plant engine is: the body's 6 free DoF moved by prescribed joint motion and the
//! feet's contacts. Two engines implement it: [`crate::reduced`] (the default, a reduced
//! floating-base formulation) and [`crate::rapier`] (rapier3d's multibody, the reference).

use nalgebra::{Matrix3, Rotation3, Vector3};

use hexapod_model::bodies::{POINTS, Payload};
use hexapod_model::params::{Geometry, JOINTS, LEGS};

use crate::terrain::Terrain;

/// Each joint's angle (rad) and rate (rad/s) at the end of the coming step.
pub type JointTargets = [[(f64, f64); JOINTS]; LEGS];

/// Parameters of the contact model (Sec. 2).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactParams {
    /// Normal stiffness per point, N/m.
    pub stiffness: f64,
    /// Normal damping per point, N s/m.
    pub damping: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// Tangential damping of the sticking contact, N s/m: a sticking point creeps at
    /// (friction force) / this.
    pub stick_damping: f64,
    /// Penetration over which the normal damper ramps in, m (0: the literal law, whose force
    /// jumps by c |δ̇| at the surface). docs/decisions.md, "The damper at zero depth".
    pub damping_depth: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        Self { stiffness: 1e5, damping: 1e4, friction: 0.35, stick_damping: 1e6, damping_depth: 0.0 }
    }
}

impl ContactParams {
    /// The share of the damper c at penetration `depth` and its derivative by the depth
    /// (1/m): the cubic step s(x) = x² (3 − 2x), x = depth / `damping_depth`, of the
    /// multibody tools' IMPACT contact function; 1 at or beyond `damping_depth` (at every
    /// penetration when it is 0) and 0 outside the ground.
    pub fn damper_share(&self, depth: f64) -> (f64, f64) {
        let d = self.damping_depth;
        if depth >= d {
            return (1.0, 0.0);
        }
        if depth <= 0.0 {
            return (0.0, 0.0);
        }
        let x = depth / d;
        (x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x) / d)
    }

    /// The normal force of a point at penetration `depth` moving along the normal at
    /// `normal_velocity` (negative: closing), before the unilateral cut: k δ − c s(δ) δ̇; with
    /// the damper's share s and its derivative ([`Self::damper_share`]).
    pub fn normal_force(&self, depth: f64, normal_velocity: f64) -> (f64, (f64, f64)) {
        let share = self.damper_share(depth);
        (self.stiffness * depth - self.damping * share.0 * normal_velocity, share)
    }
}

/// Robot pose at the start.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct InitialPose {
    pub x: f64,
    pub y: f64,
    pub yaw: f64,
    pub angles: [[f64; JOINTS]; LEGS],
}

/// What an engine is built from: the robot, where it starts, the contact model, the ground
/// and the physics step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup {
    pub geometry: Geometry,
    pub payload: Payload,
    pub pose: InitialPose,
    pub contact: ContactParams,
    pub terrain: Terrain,
    /// Physics step, s.
    pub step: f64,
}

/// One sole point after a step.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PointContact {
    /// Position, world, m.
    pub position: Vector3<f64>,
    /// Force of the ground on the point in the last step (normal and friction), world, N.
    pub force: Vector3<f64>,
    /// Its component along the surface normal, N (0 when not in contact).
    pub normal_force: f64,
    /// Depth below the surface, m (0 when above it).
    pub depth: f64,
}

impl PointContact {
    /// A point at rest at `position`: the ground carries it with the spring alone (the damper
    /// and the friction see no motion). Both engines start from this, so the outputs at t = 0
    /// are the standing robot's forces, not "no step yet".
    pub fn at_rest(position: Vector3<f64>, terrain: &Terrain, contact: &ContactParams) -> Self {
        match terrain.penetration(&position) {
            Some(pen) => {
                let normal_force = contact.stiffness * pen.depth;
                Self { position, force: pen.normal * normal_force, normal_force, depth: pen.depth }
            }
            None => Self { position, ..Self::default() },
        }
    }
}

/// A plant engine.
pub trait Engine {
    /// One physics step; the joints reach `targets` at its end.
    fn step(&mut self, targets: &JointTargets);
    /// Body pose: body-frame origin (the body link's CoM, m) and rotation body → world.
    fn body_pose(&self) -> (Vector3<f64>, Rotation3<f64>);
    /// Body linear velocity (m/s) and angular velocity (rad/s), world frame.
    fn body_velocity(&self) -> (Vector3<f64>, Vector3<f64>);
    /// Joint angles (rad) and rates (rad/s), as the encoders see them.
    fn joint_states(&self) -> ([[f64; JOINTS]; LEGS], [[f64; JOINTS]; LEGS]);
    /// Torque of the contact forces about each leg's rotating axis in the last step, N m,
    /// positive in the joint's positive direction: the load on the rotating link.
    fn rotating_load_torques(&self) -> [f64; LEGS];
    /// The four sole points of a leg after the last step.
    fn contacts(&self, leg: usize) -> &[PointContact; POINTS];
    /// Sole centre (world, m) and its velocity (m/s).
    fn sole(&self, leg: usize) -> (Vector3<f64>, Vector3<f64>);
    /// The ground.
    fn terrain(&self) -> &Terrain;
    /// Whole-robot mass (kg) and inertia about its CoM in the body frame (kg m²).
    fn total_inertia(&self) -> (f64, Matrix3<f64>);

    /// Normal force on a foot (N), the sum over its points.
    fn foot_force(&self, leg: usize) -> f64 {
        self.contacts(leg).iter().map(|c| c.normal_force).sum()
    }

    /// Deepest penetration of a foot's points, m (0 when none is below the surface).
    fn foot_penetration(&self, leg: usize) -> f64 {
        self.contacts(leg).iter().map(|c| c.depth).fold(0.0, f64::max)
    }

    /// Tangential speed of a foot in contact, m/s (0 when the foot is in the air).
    fn slip_speed(&self, leg: usize) -> f64 {
        if self.foot_force(leg) <= 0.0 {
            return 0.0;
        }
        let (p, v) = self.sole(leg);
        let n = self.terrain().penetration(&p).map(|p| p.normal).unwrap_or_else(Vector3::z);
        (v - n * v.dot(&n)).norm()
    }
}
