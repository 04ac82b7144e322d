//! The robot in rapier3d: 19 rigid bodies (body, and rotating link, thigh, shank per leg)
//! joined by revolute joints, and a penalty contact model of the feet.
//!
//! Joints: the angle of each revolute joint is driven to the state of its actuator
//! (Eq. 1, [`crate::actuator`]) kinematically (the multibody never changes their velocities),
//! which is what a self-locking worm gear does: the load never back-drives it. The floating
//! body gets the reaction of each change of the joints' rates (`World::reaction_to_rates`),
//! which rapier does not apply to a kinematic joint.
//!
//! Contacts: four points under each sole, each a spring (k, N/m) and damper (c, N s/m)
//! along the surface normal and Coulomb friction μ, as in Sec. 2. An explicit penalty force
//! with c = 10⁴ N s/m on a point that carries ≈ 2 kg diverges at 1 ms, so each active contact
//! point is a rapier joint between the ground and the shank whose normal axis carries a
//! force-based spring-damper motor (k, c): rapier integrates it implicitly (backward Euler),
//! which is stable for any k, c and still yields the static sinking weight / Σk. The two
//! tangential axes carry velocity motors with target 0 whose force is capped at μ F_n, in
//! the direction of the previous step's friction force: stick below the cap, slip at it.

use hexapod_model::bodies::{self, POINTS, sole_points};
use hexapod_model::kinematics::joint_axes;
use hexapod_model::params::{self, JOINTS, LEGS};
use nalgebra::{Isometry3, Rotation3, UnitQuaternion, Vector3};
use rapier3d_f64::dynamics::MultibodyJointHandle;
use rapier3d_f64::math::{Pose, Rotation as GRot, Vector as GVec};
use rapier3d_f64::prelude::*;

use crate::engine::{ContactParams, Engine, JointTargets, PointContact, Setup};
use crate::terrain::Terrain;

pub(crate) fn gv(v: &Vector3<f64>) -> GVec {
    GVec::new(v.x, v.y, v.z)
}
pub(crate) fn nv(v: GVec) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}
fn gq(q: &UnitQuaternion<f64>) -> GRot {
    GRot::from_xyzw(q.i, q.j, q.k, q.w)
}
pub(crate) fn nq(q: &GRot) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z))
}
fn gpose(p: &Isometry3<f64>) -> Pose {
    Pose::from_parts(gv(&p.translation.vector), gq(&p.rotation))
}

#[derive(Clone, serde::Serialize, serde::Deserialize)]
struct ContactPoint {
    joint: ImpulseJointHandle,
    /// Point in the shank's frame, m.
    local: Vector3<f64>,
    /// Normal force of the last step, N.
    force: f64,
    /// Penetration after the last step, m (0 when not touching).
    depth: f64,
    /// Unit direction of the last friction force in the tangent basis.
    friction_dir: [f64; 2],
    /// Force of the ground on the shank at this point in the last step (normal and friction),
    /// in the contact frame (x, y tangential, z along the normal), N; zero when not in contact.
    push: Vector3<f64>,
}

/// The rapier world of the robot. Serialized with rapier's own serde support; the pipeline is
/// workspace only (see `Clone`) and is created afresh.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct World {
    #[serde(skip, default = "PhysicsPipeline::new")]
    pipeline: PhysicsPipeline,
    integration: IntegrationParameters,
    islands: IslandManager,
    broad_phase: DefaultBroadPhase,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    joints: ImpulseJointSet,
    multibody: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    ground: RigidBodyHandle,
    body: RigidBodyHandle,
    links: [[RigidBodyHandle; JOINTS]; LEGS],
    /// Index of each leg joint's degree of freedom in the multibody's generalized coordinates.
    dofs: [[usize; JOINTS]; LEGS],
    /// Each leg joint's axis in its link's frame (the body's orientation at the zero
    /// configuration).
    axes: [[Vector3<f64>; JOINTS]; LEGS],
    multibody_handle: MultibodyJointHandle,
    contacts: Vec<[ContactPoint; POINTS]>,
    /// What the engine reports of each point after a step.
    points: [[PointContact; POINTS]; LEGS],
    pub contact: ContactParams,
    pub terrain: Terrain,
}

impl Clone for World {
    fn clone(&self) -> Self {
        Self {
            // Workspace only: nothing of the simulation state lives in the pipeline.
            pipeline: PhysicsPipeline::new(),
            integration: self.integration,
            islands: self.islands.clone(),
            broad_phase: self.broad_phase.clone(),
            narrow_phase: self.narrow_phase.clone(),
            bodies: self.bodies.clone(),
            colliders: self.colliders.clone(),
            joints: self.joints.clone(),
            multibody: self.multibody.clone(),
            soft_bodies: self.soft_bodies.clone(),
            ccd: self.ccd.clone(),
            ground: self.ground,
            body: self.body,
            links: self.links,
            dofs: self.dofs,
            axes: self.axes,
            multibody_handle: self.multibody_handle,
            contacts: self.contacts.clone(),
            points: self.points,
            contact: self.contact,
            terrain: self.terrain,
        }
    }
}

/// One body's, or the whole robot's, mass (kg), CoM (m, world) and inertia about it (kg m², world).
type MassPart = (f64, Vector3<f64>, nalgebra::Matrix3<f64>);

/// Solver substeps per physics step and PGS sweeps per substep.
pub const SUBSTEPS: usize = 1;
pub const PGS_ITERATIONS: usize = 16;

impl World {
    /// Builds the robot standing on the terrain at `pose`, its body lowered so that the
    /// contact springs carry the weight (static sinking weight / Σk).
    pub fn new(setup: &Setup) -> Self {
        let Setup { geometry: ref g, ref payload, ref pose, contact, terrain, step } = *setup;
        let mut integration = IntegrationParameters { dt: step, ..Default::default() };
        // The 24 soft contacts are coupled through the robot; too few PGS sweeps leave them
        // too soft (4 sweeps: static sinking 45 % off). One substep with 16 sweeps carries the
        // weight with the paper's static sinking within about 2 % (1.9-2.1 %, tests/contact.rs);
        // Σ f_n stays 1e-5-5e-4 of the weight off; a second substep doubles the cost
        // (rapier rebuilds the multibody mass matrix per substep). Measured: docs/decisions.md.
        integration.num_solver_iterations = SUBSTEPS;
        integration.num_internal_pgs_iterations = PGS_ITERATIONS;
        let mut bodies = RigidBodySet::new();
        let mut joints = ImpulseJointSet::new();
        let ground = bodies.insert(RigidBodyBuilder::fixed());

        // The body lowered so that the springs carry the weight at the initial angles.
        let n_points = (LEGS * POINTS) as f64;
        let sink = (params::TOTAL_MASS + payload.mass) * params::GRAVITY / (n_points * contact.stiffness);
        let body_pose = Isometry3::from_parts(
            Vector3::new(pose.x, pose.y, -bodies::lowest_point(g, &pose.angles) - sink).into(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), pose.yaw),
        );

        let mass = bodies::body();
        let mut body_mass = MassProperties::new(gv(&mass.com), mass.mass, gv(&mass.inertia));
        if payload.mass > 0.0 {
            let p = payload.mass_props();
            body_mass += MassProperties::new(gv(&p.com), p.mass, gv(&p.inertia));
        }
        let body = bodies.insert(
            RigidBodyBuilder::dynamic().pose(gpose(&body_pose)).can_sleep(false).additional_mass_properties(body_mass),
        );

        let mut links = [[body; JOINTS]; LEGS];
        let mut axes = [[Vector3::zeros(); JOINTS]; LEGS];
        let mut multibody = MultibodyJointSet::new();
        let mut joint_handles = [[None; JOINTS]; LEGS];
        let mut contacts = Vec::with_capacity(LEGS);
        for leg in 0..LEGS {
            let specs = bodies::leg_links(leg, g);
            let mut parent = body;
            let mut parent_origin = Vector3::zeros();
            for (j, spec) in specs.iter().enumerate() {
                let mp = spec.mass;
                // Built at the zero configuration; the initial angles are applied below.
                let zero_pose = body_pose * Isometry3::from(nalgebra::Translation3::from(spec.joint));
                let handle = bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .pose(gpose(&zero_pose))
                        .can_sleep(false)
                        .additional_mass_properties(MassProperties::new(gv(&mp.com), mp.mass, gv(&mp.inertia))),
                );
                let joint = RevoluteJointBuilder::new(gv(&spec.axis))
                    .local_anchor1(gv(&(spec.joint - parent_origin)))
                    .local_anchor2(GVec::ZERO)
                    .contacts_enabled(false);
                // Kinematic: the engine never changes the joint's velocity, the worm gear
                // (the actuator model) does.
                joint_handles[leg][j] = multibody.insert_kinematic(parent, handle, joint, true);
                links[leg][j] = handle;
                axes[leg][j] = spec.axis;
                parent = handle;
                parent_origin = spec.joint;
            }
            let shank = links[leg][2];
            let knee = specs[2].joint;
            contacts.push(std::array::from_fn(|k| {
                let local = sole_points(leg, g)[k] - knee;
                let mut joint = GenericJointBuilder::new(JointAxesMask::empty()).contacts_enabled(false).build();
                joint.set_enabled(false);
                let handle = joints.insert(ground, shank, joint, true);
                ContactPoint {
                    joint: handle,
                    local,
                    force: 0.0,
                    depth: 0.0,
                    friction_dir: [0.0; 2],
                    push: Vector3::zeros(),
                }
            }));
        }
        let multibody_handle = joint_handles[0][0].expect("the leg joints form one multibody");
        let mut dofs = [[0; JOINTS]; LEGS];
        {
            let (mb, _) = multibody.get_mut(multibody_handle).expect("multibody exists");
            let mut disp = vec![0.0; mb.ndofs()];
            for leg in 0..LEGS {
                for j in 0..JOINTS {
                    let h = joint_handles[leg][j].expect("leg joint inserted");
                    let id = multibody.rigid_body_link(RigidBodyHandle(h.0)).expect("link").id;
                    let (mb, _) = multibody.get_mut(multibody_handle).expect("multibody exists");
                    let dof = mb.link(id).expect("link").assembly_id();
                    dofs[leg][j] = dof;
                    disp[dof] = pose.angles[leg][j];
                }
            }
            let (mb, _) = multibody.get_mut(multibody_handle).expect("multibody exists");
            mb.apply_displacements(&disp);
            mb.forward_kinematics(&bodies, true);
            mb.update_rigid_bodies(&mut bodies, true);
        }

        // The mass properties now, not at the first step (the first step's reaction to the
        // joints' rates needs them).
        let colliders = ColliderSet::new();
        let handles: Vec<_> = bodies.iter().map(|(h, _)| h).collect();
        for h in handles {
            bodies[h].recompute_mass_properties_from_colliders(&colliders);
        }

        let mut world = Self {
            pipeline: PhysicsPipeline::new(),
            integration,
            islands: IslandManager::new(),
            broad_phase: DefaultBroadPhase::default(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            joints,
            multibody,
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            ground,
            body,
            links,
            dofs,
            axes,
            multibody_handle,
            contacts,
            points: [[PointContact::default(); POINTS]; LEGS],
            contact,
            terrain,
        };
        world.measure_at_rest();
        world
    }

    /// Every point's contact state at rest, before the first step.
    fn measure_at_rest(&mut self) {
        for leg in 0..LEGS {
            for k in 0..POINTS {
                let (p, _) = self.point_state(leg, &self.contacts[leg][k].local);
                let at_rest = PointContact::at_rest(p, &self.terrain, &self.contact);
                self.contacts[leg][k].force = at_rest.normal_force;
                self.contacts[leg][k].depth = at_rest.depth;
                self.points[leg][k] = at_rest;
            }
        }
    }

    /// Joint angles (rad): the multibody's generalized coordinates.
    fn joint_coordinates(&self) -> [[f64; JOINTS]; LEGS] {
        let mut q = [[0.0; JOINTS]; LEGS];
        if let Some((mb, _)) = self.multibody.get(self.multibody_handle) {
            for link in mb.links().skip(1) {
                for leg in 0..LEGS {
                    for j in 0..JOINTS {
                        if link.assembly_id() == self.dofs[leg][j] {
                            // A revolute joint's free coordinate is its angular x.
                            q[leg][j] = link.joint().coords()[3];
                        }
                    }
                }
            }
        }
        q
    }

    /// Moves the whole robot by `d` (m), for tests (e.g. into free flight).
    pub fn translate(&mut self, d: Vector3<f64>) {
        let p = nv(self.bodies[self.body].translation()) + d;
        self.bodies[self.body].set_translation(gv(&p), true);
        if let Some((mb, _)) = self.multibody.get_mut(self.multibody_handle) {
            mb.forward_kinematics(&self.bodies, true);
            mb.update_rigid_bodies(&mut self.bodies, true);
        }
        self.measure_at_rest();
    }

    /// Each of the 19 bodies' mass (kg), world CoM (m) and world inertia about its CoM (kg m²):
    /// the body, then leg 1's rotating link, thigh and shank, leg 2's, ...
    fn mass_parts(&self) -> [MassPart; 1 + LEGS * JOINTS] {
        std::array::from_fn(|k| {
            let h = if k == 0 { self.body } else { self.links[(k - 1) / JOINTS][(k - 1) % JOINTS] };
            let rb = &self.bodies[h];
            let mp = rb.mass_properties().local_mprops;
            let com = nv(rb.position().transform_point(mp.local_com));
            let r = (nq(rb.rotation()) * nq(&mp.principal_inertia_local_frame)).to_rotation_matrix();
            let own =
                r.matrix() * nalgebra::Matrix3::from_diagonal(&nv(mp.principal_inertia())) * r.matrix().transpose();
            (mp.mass(), com, own)
        })
    }

    /// The whole robot's mass (kg), CoM (m) and inertia about it (kg m²), world, from
    /// [`Self::mass_parts`].
    fn composite(parts: &[MassPart]) -> MassPart {
        let mass: f64 = parts.iter().map(|p| p.0).sum();
        let com = parts.iter().map(|p| p.0 * p.1).sum::<Vector3<f64>>() / mass;
        let mut inertia = nalgebra::Matrix3::zeros();
        for (m, c, own) in parts {
            let d = c - com;
            inertia += own + *m * (d.dot(&d) * nalgebra::Matrix3::identity() - d * d.transpose());
        }
        (mass, com, inertia)
    }

    /// The physics step, s.
    pub fn step_size(&self) -> f64 {
        self.integration.dt
    }

    /// One physics step; the joints are driven to `targets` (angle rad, rate rad/s) by the
    /// end of it.
    fn advance(&mut self, targets: &JointTargets) {
        let h = self.integration.dt;
        let current = self.joint_coordinates();
        // Reach the actuator's angle exactly at the end of the step.
        let rates: [[f64; JOINTS]; LEGS] =
            std::array::from_fn(|leg| std::array::from_fn(|j| (targets[leg][j].0 - current[leg][j]) / h));
        let (dv, dw) = self.reaction_to_rates(&rates);
        if let Some((mb, _)) = self.multibody.get_mut(self.multibody_handle) {
            let mut v = mb.generalized_velocity_mut();
            for leg in 0..LEGS {
                for j in 0..JOINTS {
                    v[self.dofs[leg][j]] = rates[leg][j];
                }
            }
            // The free root's velocity: its CoM's linear velocity, then its angular velocity (world).
            for k in 0..3 {
                v[k] += dv[k];
                v[3 + k] += dw[k];
            }
        }
        self.update_contacts();
        self.pipeline.step(
            GVec::new(0.0, 0.0, -params::GRAVITY),
            &self.integration,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.joints,
            &mut self.multibody,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
        self.measure_contacts();
    }

    /// The change of the free body's velocity (of its CoM, and angular; world) that keeps the
    /// whole robot's momentum when the joints' rates change to `rates` at the start of a step.
    ///
    /// Setting a kinematic joint's velocity in rapier changes the links' velocities and nothing
    /// else: the reaction on the floating body, which the worm gear's torque gives in the real
    /// robot, is missing, and in free flight the robot's momentum would jump at every change of
    /// rate. Here the legs' change of momentum, from rapier's own link poses and masses, is
    /// cancelled by a rigid change of the whole robot's velocity: with δP and δH_c (about the
    /// robot's CoM c) the legs' change, Δω = −I_c⁻¹ δH_c and Δv_o = −δP / M − Δω × (c − o) at
    /// the body's CoM o.
    fn reaction_to_rates(&self, rates: &[[f64; JOINTS]; LEGS]) -> (Vector3<f64>, Vector3<f64>) {
        let Some((mb, _)) = self.multibody.get(self.multibody_handle) else {
            return (Vector3::zeros(), Vector3::zeros());
        };
        let old = mb.generalized_velocity();
        let parts = self.mass_parts();
        let (mass, com, inertia) = Self::composite(&parts);
        let (mut dp, mut dh) = (Vector3::zeros(), Vector3::zeros());
        for leg in 0..LEGS {
            // Each joint's world axis and position (the link frame's origin is at its joint).
            let joints: [(Vector3<f64>, Vector3<f64>); JOINTS] = std::array::from_fn(|j| {
                let rb = &self.bodies[self.links[leg][j]];
                (nq(rb.rotation()) * self.axes[leg][j], nv(rb.translation()))
            });
            for i in 0..JOINTS {
                let (m, c, own) = &parts[1 + leg * JOINTS + i];
                let (mut v, mut w) = (Vector3::zeros(), Vector3::zeros());
                for (j, (axis, at)) in joints.iter().enumerate().take(i + 1) {
                    let d = rates[leg][j] - old[self.dofs[leg][j]];
                    w += axis * d;
                    v += axis.cross(&(c - at)) * d;
                }
                dp += *m * v;
                dh += (c - com).cross(&(*m * v)) + own * w;
            }
        }
        let dw = -inertia.cholesky().map(|ch| ch.solve(&dh)).unwrap_or_else(Vector3::zeros);
        let root = nv(self.bodies[self.body].center_of_mass());
        (-dp / mass - dw.cross(&(com - root)), dw)
    }

    /// World position and velocity of a contact point.
    fn point_state(&self, leg: usize, local: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let rb = &self.bodies[self.links[leg][2]];
        let p = rb.position().transform_point(gv(local));
        (nv(p), nv(rb.velocity_at_point(p)))
    }

    /// Switches each contact joint on or off and sets its frames and motors for the step.
    fn update_contacts(&mut self) {
        let c = self.contact;
        for leg in 0..LEGS {
            let shank_rot = *self.bodies[self.links[leg][2]].rotation();
            for k in 0..POINTS {
                let local = self.contacts[leg][k].local;
                let (p, v) = self.point_state(leg, &local);
                let pen = self.terrain.penetration(&p);
                let active = pen.filter(|pen| c.normal_force(pen.depth, v.dot(&pen.normal)).0 > 0.0);
                let cp = &self.contacts[leg][k];
                let handle = cp.joint;
                let dir = cp.friction_dir;
                let force = cp.force;
                let Some(joint) = self.joints.get_mut(handle, false) else { continue };
                let Some(pen) = active else {
                    joint.data.set_enabled(false);
                    continue;
                };
                let n = pen.normal;
                let surface = p + pen.depth * n;
                // Frame 1 on the ground at the surface point, z along the normal.
                let rot1 = UnitQuaternion::from_rotation_matrix(&tangent_frame(&n));
                let rot1 = gq(&rot1);
                let frame1 = Pose::from_parts(gv(&surface), rot1);
                let frame2 = Pose::from_parts(gv(&local), shank_rot.inverse() * rot1);
                let data = &mut joint.data;
                data.set_enabled(true);
                data.set_local_frame1(frame1);
                data.set_local_frame2(frame2);
                // Normal: spring-damper towards the surface.
                data.set_motor_model(JointAxis::LinZ, MotorModel::ForceBased);
                // The damper's share is taken at the start-of-step depth, like the switching.
                let damping = c.damping * c.damper_share(pen.depth).0;
                data.set_motor(JointAxis::LinZ, 0.0, 0.0, c.stiffness, damping);
                data.set_motor_max_force(JointAxis::LinZ, f64::MAX);
                // Tangential: stick, or slip at μ F_n.
                let f_n = force.max(c.normal_force(pen.depth, v.dot(&n)).0);
                let (dx, dy) = if dir == [0.0; 2] {
                    (std::f64::consts::FRAC_1_SQRT_2, std::f64::consts::FRAC_1_SQRT_2)
                } else {
                    (dir[0].abs(), dir[1].abs())
                };
                for (axis, share) in [(JointAxis::LinX, dx), (JointAxis::LinY, dy)] {
                    data.set_motor_model(axis, MotorModel::ForceBased);
                    data.set_motor(axis, 0.0, 0.0, 0.0, c.stick_damping);
                    data.set_motor_max_force(axis, c.friction * f_n * share.max(0.05));
                }
            }
        }
    }

    /// Normal forces and friction directions after a step, from the impulses the solver
    /// applied in the (last) substep.
    fn measure_contacts(&mut self) {
        let dt = self.integration.dt / SUBSTEPS as f64;
        for leg in 0..LEGS {
            for k in 0..POINTS {
                let local = self.contacts[leg][k].local;
                let (p, _) = self.point_state(leg, &local);
                let handle = self.contacts[leg][k].joint;
                let Some(joint) = self.joints.get(handle) else { continue };
                let enabled = joint.data.is_enabled();
                let fx = joint.data.motors[0].impulse;
                let fy = joint.data.motors[1].impulse;
                // The motor pulls body 2 towards the surface point, so a push is negative.
                let fz = -joint.data.motors[2].impulse / dt;
                // The same holds on every axis of the contact frame (frame 1, on the ground).
                let push = Vector3::new(-fx / dt, -fy / dt, fz);
                let frame = nq(&joint.data.local_frame1.rotation);
                let cp = &mut self.contacts[leg][k];
                cp.push = Vector3::zeros();
                match self.terrain.penetration(&p) {
                    Some(pen) if enabled => {
                        cp.depth = pen.depth;
                        cp.force = fz.max(0.0);
                        cp.push = push;
                        let f = (fx * fx + fy * fy).sqrt();
                        cp.friction_dir = if f > 1e-9 * dt { [fx / f, fy / f] } else { [0.0; 2] };
                    }
                    Some(pen) => {
                        cp.depth = pen.depth;
                        cp.force = 0.0;
                    }
                    None => {
                        cp.depth = 0.0;
                        cp.force = 0.0;
                        cp.friction_dir = [0.0; 2];
                    }
                }
                self.points[leg][k] =
                    PointContact { position: p, force: frame * cp.push, normal_force: cp.force, depth: cp.depth };
            }
        }
    }
}

impl Engine for World {
    fn step(&mut self, targets: &JointTargets) {
        self.advance(targets);
    }

    /// Body pose: CoG position (m) and rotation body → world.
    fn body_pose(&self) -> (Vector3<f64>, Rotation3<f64>) {
        let rb = &self.bodies[self.body];
        (nv(rb.translation()), nq(rb.rotation()).to_rotation_matrix())
    }

    /// Body linear velocity (m/s) and angular velocity (rad/s), world frame.
    fn body_velocity(&self) -> (Vector3<f64>, Vector3<f64>) {
        let rb = &self.bodies[self.body];
        (nv(rb.linvel()), nv(rb.angvel()))
    }

    /// Measured joint angles (rad) and rates (rad/s) of all legs, as the encoders see them.
    fn joint_states(&self) -> ([[f64; JOINTS]; LEGS], [[f64; JOINTS]; LEGS]) {
        let q = self.joint_coordinates();
        let mut rates = [[0.0; JOINTS]; LEGS];
        if let Some((mb, _)) = self.multibody.get(self.multibody_handle) {
            let v = mb.generalized_velocity();
            for leg in 0..LEGS {
                for j in 0..JOINTS {
                    rates[leg][j] = v[self.dofs[leg][j]];
                }
            }
        }
        (q, rates)
    }

    fn rotating_load_torques(&self) -> [f64; LEGS] {
        let body_rotation = nq(self.bodies[self.body].rotation());
        std::array::from_fn(|leg| {
            let origin = nv(self.bodies[self.links[leg][0]].translation());
            let axis = body_rotation * joint_axes(leg)[0].into_inner();
            self.points[leg].iter().map(|c| (c.position - origin).cross(&c.force).dot(&axis)).sum()
        })
    }

    fn contacts(&self, leg: usize) -> &[PointContact; POINTS] {
        &self.points[leg]
    }

    fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    /// Sole centre (world, m) and its velocity (m/s).
    fn sole(&self, leg: usize) -> (Vector3<f64>, Vector3<f64>) {
        let centre = self.contacts[leg].iter().map(|c| c.local).sum::<Vector3<f64>>() / POINTS as f64;
        self.point_state(leg, &centre)
    }

    /// Whole-robot mass (kg) and inertia about the CoG in the body frame (kg m²) at the
    /// current configuration, from the links' mass properties.
    fn total_inertia(&self) -> (f64, nalgebra::Matrix3<f64>) {
        let (_, rot) = self.body_pose();
        let (mass, _, inertia) = Self::composite(&self.mass_parts());
        (mass, rot.matrix().transpose() * inertia * rot.matrix())
    }
}

/// An orthonormal frame whose z axis is `n`; x and y span the tangent plane (x along world x
/// when possible).
fn tangent_frame(n: &Vector3<f64>) -> Rotation3<f64> {
    let reference = if n.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let t1 = (reference - n * n.dot(&reference)).normalize();
    let t2 = n.cross(&t1);
    Rotation3::from_basis_unchecked(&[t1, t2, *n])
}
