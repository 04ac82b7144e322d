//! The reduced floating-base engine: the robot's 6 free DoF under prescribed joint motion.
//!
//! The worm gears are self-locking (Sec. 2), so every joint angle is its actuator's state
//! (Eq. 1, integrated exactly in [`crate::actuator`]) and only the body's 6 DoF are free. The
//! engine keeps the whole robot's momentum as its state: the linear momentum P and the
//! angular momentum H about the robot's CoM c. Over a step of length h
//!
//! ```text
//! P⁺ = P + h (M g + Σ f_k)              H⁺ = H + h Σ (x_k − c) × f_k
//! v⁺ = P⁺ / M                           ω⁺ = I_c(θ⁺)⁻¹ (H⁺ − h_legs(θ⁺, θ̇⁺))
//! c⁺ = c + h v⁺                          R⁺ = exp(h ω⁺) R
//! ```
//!
//! where I_c is the composite inertia of the 19 bodies about their CoM at the joint angles
//! θ⁺ reached at the end of the step, h_legs the angular momentum of the legs' motion relative
//! to the body, and f_k the contact forces at the 24 sole points. The legs' accelerations, the
//! Coriolis and the gyroscopic terms are all in the change of I_c and h_legs, so in free
//! flight P changes by gravity alone and H stays exactly constant, whatever the legs do.
//!
//! Contacts are the paper's spring-dampers (Sec. 2: k, c per point) with Coulomb friction,
//! the same model as the rapier engine: normal force f_n = max(0, k δ⁺ − c s(δ⁺) n·u⁺) with the
//! penetration δ⁺ at the end of the step, the point velocity u⁺ and the damper's share s
//! ([`ContactParams::damper_share`], 1 unless `damping_depth` ramps it in); a sticking point is held
//! by the damper `stick_damping` up to μ f_n, beyond which it slips at μ f_n. The forces are
//! taken at the end-of-step velocities (v⁺, ω⁺) — backward Euler, stable for any k and c at
//! any step — and the six equations solved by Newton's method on the 6×6 system.

use nalgebra::{Matrix3, Matrix6, Rotation3, UnitQuaternion, Vector3, Vector6};

use hexapod_model::bodies::{self, LegMotion, LinkSpec, MassProps, POINTS, Payload};
use hexapod_model::kinematics::LegAngles;
use hexapod_model::params::{self, Geometry, JOINTS, LEGS};

use crate::engine::{ContactParams, Engine, JointTargets, PointContact, Setup};
use crate::terrain::Terrain;

/// Points up to this far above the surface are candidates of a step (m): a contact that closes
/// within the step acts in it. 5 mm is what a point approaching at 5 m/s covers in 1 ms.
const CONTACT_MARGIN: f64 = 0.005;
/// Newton iterations per step at most, and the tolerance on the momentum residual (N s).
const MAX_NEWTON: usize = 30;
const NEWTON_TOL: f64 = 1e-10;

/// The robot's body-frame kinematics at one set of joint angles and rates.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Configuration {
    /// The robot's CoM, body frame, m.
    com: Vector3<f64>,
    /// Its velocity relative to the body, body frame, m/s.
    com_rate: Vector3<f64>,
    /// Composite inertia about the CoM, body frame, kg m².
    inertia: Matrix3<f64>,
    /// Angular momentum of the legs' relative motion about the CoM, body frame, N m s.
    leg_momentum: Vector3<f64>,
    /// Contact points and their velocities relative to the body, body frame.
    points: [[(Vector3<f64>, Vector3<f64>); POINTS]; LEGS],
    /// Each rotating axis's origin and direction, body frame (for the load on it).
    rotating_axis: [(Vector3<f64>, Vector3<f64>); LEGS],
}

/// The fixed description of the robot the engine moves.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Robot {
    geometry: Geometry,
    body: MassProps,
    /// The payload on the body (a point mass; mass 0 when there is none).
    payload: MassProps,
    links: [[LinkSpec; JOINTS]; LEGS],
    /// Sole points at the zero configuration, body frame.
    soles: [[Vector3<f64>; POINTS]; LEGS],
    mass: f64,
}

impl Robot {
    fn new(g: &Geometry, payload: &Payload) -> Self {
        let links = std::array::from_fn(|leg| bodies::leg_links(leg, g));
        let body = bodies::body();
        let payload = payload.mass_props();
        let mass = body.mass + links.iter().flatten().map(|l: &LinkSpec| l.mass.mass).sum::<f64>() + payload.mass;
        Self { geometry: *g, body, payload, links, soles: std::array::from_fn(|leg| bodies::sole_points(leg, g)), mass }
    }

    fn configuration(&self, q: &[LegAngles; LEGS], qd: &[LegAngles; LEGS]) -> Configuration {
        // (mass, CoM, CoM velocity, inertia about its CoM, angular velocity), body frame
        let mut parts =
            [(0.0, Vector3::zeros(), Vector3::zeros(), Matrix3::zeros(), Vector3::zeros()); 1 + LEGS * JOINTS + 1];
        parts[0] = (
            self.body.mass,
            self.body.com,
            Vector3::zeros(),
            Matrix3::from_diagonal(&self.body.inertia),
            Vector3::zeros(),
        );
        let mut points = [[(Vector3::zeros(), Vector3::zeros()); POINTS]; LEGS];
        let mut rotating_axis = [(Vector3::zeros(), Vector3::zeros()); LEGS];
        for leg in 0..LEGS {
            let m = LegMotion::new(leg, &self.geometry, &q[leg], &qd[leg]);
            for (j, link) in self.links[leg].iter().enumerate() {
                let com = m.point(j, &link.joint, &(link.joint + link.mass.com));
                parts[1 + leg * JOINTS + j] = (
                    link.mass.mass,
                    com,
                    m.point_velocity(j, &com),
                    link.mass.inertia_in(&m.rotation[j]),
                    m.angular_velocity(j),
                );
            }
            let knee = self.links[leg][2].joint;
            for (k, p) in self.soles[leg].iter().enumerate() {
                let x = m.point(2, &knee, p);
                points[leg][k] = (x, m.point_velocity(2, &x));
            }
            rotating_axis[leg] = (m.origin[0], m.axis[0]);
        }
        // Last, so that without a payload (mass 0: terms of exactly 0) every sum is unchanged.
        parts[1 + LEGS * JOINTS] =
            (self.payload.mass, self.payload.com, Vector3::zeros(), Matrix3::zeros(), Vector3::zeros());
        let com = parts.iter().map(|p| p.0 * p.1).sum::<Vector3<f64>>() / self.mass;
        let com_rate = parts.iter().map(|p| p.0 * p.2).sum::<Vector3<f64>>() / self.mass;
        let mut inertia = Matrix3::zeros();
        let mut leg_momentum = Vector3::zeros();
        for (m, c, cd, own, w) in &parts {
            let d = c - com;
            inertia += own + *m * (d.dot(&d) * Matrix3::identity() - d * d.transpose());
            leg_momentum += *m * d.cross(&(cd - com_rate)) + own * w;
        }
        Configuration { com, com_rate, inertia, leg_momentum, points, rotating_axis }
    }
}

/// One contact point prepared for a step: where it is with the joints at their end-of-step
/// angles and the body where it was at the start, relative to the CoM (world frame), and its
/// mean velocity relative to the body over the step.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
struct Candidate {
    arm: Vector3<f64>,
    relative_velocity: Vector3<f64>,
    depth: f64,
    normal: Vector3<f64>,
}

/// The contact forces at one body velocity and the momentum balance's residual there.
#[derive(Default)]
struct Evaluation {
    forces: [[Vector3<f64>; POINTS]; LEGS],
    normal_forces: [[f64; POINTS]; LEGS],
    derivatives: [[Matrix3<f64>; POINTS]; LEGS],
    residual: Vector6<f64>,
}

/// The contact force at one point for the body velocity `nu` = (v, ω), and its derivative.
fn contact_force(c: &ContactParams, h: f64, p: &Candidate, nu: &Vector6<f64>) -> (Vector3<f64>, f64, Matrix3<f64>) {
    let v = nu.fixed_rows::<3>(0).into_owned();
    let w = nu.fixed_rows::<3>(3).into_owned();
    let body_motion = v + w.cross(&p.arm);
    let u = body_motion + p.relative_velocity;
    let n = p.normal;
    let depth = p.depth - h * n.dot(&body_motion);
    let u_n = n.dot(&u);
    let (f_n, (share, dshare)) = c.normal_force(depth, u_n);
    // Unilateral: only a point inside the ground at the end of the step, and only pushing.
    if depth <= 0.0 || f_n <= 0.0 {
        return (Vector3::zeros(), 0.0, Matrix3::zeros());
    }
    // d f_n / d u (the point's velocity; its displacement over the step is h u, so
    // d δ⁺ / d u = −h nᵀ, which also moves the damper's share s(δ⁺)).
    let dfn = -(c.stiffness * h + c.damping * share - c.damping * u_n * dshare * h) * n.transpose();
    let tangential = Matrix3::identity() - n * n.transpose();
    let vt = tangential * u;
    let stick = c.stick_damping * vt.norm();
    let cap = c.friction * f_n;
    let (f_t, dft) = if stick <= cap {
        (-c.stick_damping * vt, -c.stick_damping * tangential)
    } else {
        let speed = vt.norm();
        let dir = vt / speed;
        let turn = (Matrix3::identity() - dir * dir.transpose()) * tangential / speed;
        (-cap * dir, -dir * (c.friction * dfn) - cap * turn)
    };
    (f_n * n + f_t, f_n, n * dfn + dft)
}

/// The cross-product matrix [a]× (so that [a]× b = a × b).
fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    a.cross_matrix()
}

/// The reduced floating-base world.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Reduced {
    robot: Robot,
    h: f64,
    contact: ContactParams,
    terrain: Terrain,
    /// Joint angles and rates at the end of the last step, rad, rad/s.
    q: [LegAngles; LEGS],
    qd: [LegAngles; LEGS],
    /// The robot's CoM (world, m), body rotation, linear momentum (N s) and angular momentum
    /// about the CoM (world, N m s).
    com: Vector3<f64>,
    rotation: UnitQuaternion<f64>,
    /// The same rotation as a matrix.
    rotation_matrix: Rotation3<f64>,
    momentum: Vector3<f64>,
    angular_momentum: Vector3<f64>,
    /// Body (frame-origin) velocity and angular velocity, world.
    velocity: Vector3<f64>,
    omega: Vector3<f64>,
    /// The configuration at (q, qd).
    config: Configuration,
    /// The contact state of every point after the last step.
    contacts: [[PointContact; POINTS]; LEGS],
    /// Steps whose Newton iteration stopped at MAX_NEWTON without reaching NEWTON_TOL.
    pub unconverged_steps: u64,
    /// Contact-force evaluations over all steps (Newton iterations and line-search trials; a
    /// cost figure for the benchmark).
    pub newton_iterations: u64,
}

impl Reduced {
    /// The robot standing on the terrain at `pose`, at rest, its body lowered so that the
    /// contact springs carry the weight (static sinking weight / Σk).
    pub fn new(setup: &Setup) -> Self {
        let Setup { geometry: ref g, ref payload, ref pose, contact, terrain, step } = *setup;
        let robot = Robot::new(g, payload);
        let q = pose.angles;
        let qd = [[0.0; JOINTS]; LEGS];
        let config = robot.configuration(&q, &qd);
        let sink = robot.mass * params::GRAVITY / ((LEGS * POINTS) as f64 * contact.stiffness);
        let origin = Vector3::new(pose.x, pose.y, -bodies::lowest_point(g, &q) - sink);
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), pose.yaw);
        let mut world = Self {
            robot,
            h: step,
            contact,
            terrain,
            q,
            qd,
            com: origin + rotation * config.com,
            rotation,
            rotation_matrix: rotation.to_rotation_matrix(),
            momentum: Vector3::zeros(),
            angular_momentum: Vector3::zeros(),
            velocity: Vector3::zeros(),
            omega: Vector3::zeros(),
            config,
            contacts: [[PointContact::default(); POINTS]; LEGS],
            unconverged_steps: 0,
            newton_iterations: 0,
        };
        world.measure_at_rest();
        world
    }

    /// Linear momentum (N s) and angular momentum about the CoM (N m s), world frame.
    pub fn momenta(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.momentum, self.angular_momentum)
    }

    /// The robot's CoM, world frame, m.
    pub fn com(&self) -> Vector3<f64> {
        self.com
    }

    /// Kinetic energy of the 19 bodies, J.
    pub fn kinetic_energy(&self) -> f64 {
        let r = self.rotation_matrix;
        let w_body = r.transpose() * self.omega;
        // ½ M v_c² + ½ Σ (m |ω × d + ḋ|² + ω_k·I_k ω_k) computed through the composite terms.
        let inertia = self.config.inertia;
        0.5 * self.momentum.norm_squared() / self.robot.mass
            + 0.5 * w_body.dot(&(inertia * w_body))
            + w_body.dot(&self.config.leg_momentum)
            + 0.5 * self.relative_kinetic_energy()
    }

    /// Twice the kinetic energy of the legs' motion relative to the body, about the CoM, J.
    fn relative_kinetic_energy(&self) -> f64 {
        let g = &self.robot.geometry;
        let cfg = &self.config;
        let mut e = 0.0;
        for leg in 0..LEGS {
            let m = LegMotion::new(leg, g, &self.q[leg], &self.qd[leg]);
            for (j, link) in self.robot.links[leg].iter().enumerate() {
                let com = m.point(j, &link.joint, &(link.joint + link.mass.com));
                let v = m.point_velocity(j, &com) - cfg.com_rate;
                let w = m.angular_velocity(j);
                e += link.mass.mass * v.norm_squared() + w.dot(&(link.mass.inertia_in(&m.rotation[j]) * w));
            }
        }
        e
    }

    /// Moves the whole robot by `d` (world, m), for tests.
    pub fn translate(&mut self, d: Vector3<f64>) {
        self.com += d;
        self.measure_at_rest();
    }

    /// Sets the body's velocity (world frame: CoM velocity, angular velocity), for tests.
    pub fn set_velocity(&mut self, v_com: Vector3<f64>, omega: Vector3<f64>) {
        let r = self.rotation_matrix;
        self.momentum = self.robot.mass * v_com;
        self.angular_momentum = r * (self.config.inertia * (r.transpose() * omega) + self.config.leg_momentum);
        self.update_velocities();
    }

    /// Body velocities from the momenta at the current configuration.
    fn update_velocities(&mut self) {
        let r = self.rotation_matrix;
        let cfg = &self.config;
        let h_body = r.transpose() * self.angular_momentum - cfg.leg_momentum;
        let w_body = cfg.inertia.cholesky().map(|c| c.solve(&h_body)).unwrap_or_else(Vector3::zeros);
        self.omega = r * w_body;
        let v_com = self.momentum / self.robot.mass;
        // The body origin is at −com from the robot's CoM in the body frame.
        self.velocity = v_com - self.omega.cross(&(r * cfg.com)) - r * cfg.com_rate;
    }

    /// Contact state of every point at the current pose, at rest (before the first step).
    fn measure_at_rest(&mut self) {
        for leg in 0..LEGS {
            for k in 0..POINTS {
                let (x, _) = self.point_state(leg, k);
                self.contacts[leg][k] = PointContact::at_rest(x, &self.terrain, &self.contact);
            }
        }
    }

    /// Contact state of every point at the current pose, given the forces of the last step.
    fn measure(&mut self, forces: &[[Vector3<f64>; POINTS]; LEGS], normal_forces: &[[f64; POINTS]; LEGS]) {
        for leg in 0..LEGS {
            for k in 0..POINTS {
                let (x, _) = self.point_state(leg, k);
                self.contacts[leg][k] = PointContact {
                    position: x,
                    force: forces[leg][k],
                    normal_force: normal_forces[leg][k],
                    depth: self.terrain.penetration(&x).map(|p| p.depth).unwrap_or(0.0),
                };
            }
        }
    }

    /// World position and velocity of a sole point now.
    fn point_state(&self, leg: usize, k: usize) -> (Vector3<f64>, Vector3<f64>) {
        let r = self.rotation_matrix;
        let (x, xd) = self.config.points[leg][k];
        let arm = r * (x - self.config.com);
        let v_com = self.momentum / self.robot.mass;
        (self.com + arm, v_com + self.omega.cross(&arm) + r * (xd - self.config.com_rate))
    }
}

impl Engine for Reduced {
    fn step(&mut self, targets: &JointTargets) {
        let h = self.h;
        let c = self.contact;
        let m = self.robot.mass;
        let (q, qd) = (targets.map(|leg| leg.map(|(angle, _)| angle)), targets.map(|leg| leg.map(|(_, rate)| rate)));
        // The configuration at the start of the step, if the joints moved (standing still they
        // do not, and the one at the end is the same).
        let before = (q != self.q || qd != self.qd).then(|| {
            (self.q, self.qd) = (q, qd);
            std::mem::replace(&mut self.config, self.robot.configuration(&self.q, &self.qd))
        });
        let r = self.rotation_matrix;
        let cfg = &self.config;
        let inertia = r * cfg.inertia * r.transpose();
        let leg_momentum = r * cfg.leg_momentum;

        let mut candidates = [[None; POINTS]; LEGS];
        for leg in 0..LEGS {
            for k in 0..POINTS {
                let arm = r * (cfg.points[leg][k].0 - cfg.com);
                if let Some(pen) = self.terrain.contact(&(self.com + arm), CONTACT_MARGIN) {
                    // The legs' share of the point's motion over the step, as a mean velocity:
                    // then the point's displacement over the step is exactly h u⁺, and a
                    // sticking point (u⁺ = 0) does not move.
                    let start = before.as_ref().map_or(arm, |b| r * (b.points[leg][k].0 - b.com));
                    candidates[leg][k] = Some(Candidate {
                        arm,
                        relative_velocity: (arm - start) / h,
                        depth: pen.depth,
                        normal: pen.normal,
                    });
                }
            }
        }

        // Momentum after the step without contact forces.
        let p0 = self.momentum + h * m * Vector3::new(0.0, 0.0, -params::GRAVITY);
        let h0 = self.angular_momentum;
        let mut mass_matrix = Matrix6::zeros();
        mass_matrix.fixed_view_mut::<3, 3>(0, 0).copy_from(&(m * Matrix3::identity()));
        mass_matrix.fixed_view_mut::<3, 3>(3, 3).copy_from(&inertia);
        // Newton starts from the body's velocity now (the last step's solution): the contact
        // forces change little from step to step, so this start needs fewer iterations than
        // the contact-free prediction (measured: 3.1 instead of 4.0 force evaluations per
        // step walking, 1.55 instead of 2 standing; docs/decisions.md, "Plant engines").
        let mut nu = Vector6::zeros();
        nu.fixed_rows_mut::<3>(0).copy_from(&(self.momentum / m));
        if let Some(ch) = inertia.cholesky() {
            nu.fixed_rows_mut::<3>(3).copy_from(&ch.solve(&(h0 - leg_momentum)));
        }
        let evaluate = |nu: &Vector6<f64>, e: &mut Evaluation| {
            let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
            for leg in 0..LEGS {
                for k in 0..POINTS {
                    let Some(p) = &candidates[leg][k] else { continue };
                    let (f, f_n, d) = contact_force(&c, h, p, nu);
                    (e.forces[leg][k], e.normal_forces[leg][k], e.derivatives[leg][k]) = (f, f_n, d);
                    force += f;
                    torque += p.arm.cross(&f);
                }
            }
            let momentum = mass_matrix * nu;
            e.residual = Vector6::from_iterator(
                (momentum.fixed_rows::<3>(0) - p0 - h * force)
                    .iter()
                    .chain((momentum.fixed_rows::<3>(3) - (h0 - leg_momentum) - h * torque).iter())
                    .copied(),
            );
        };
        // the current evaluation and the trial: `evals[cur]`, `evals[1 - cur]`
        let mut evals = [Evaluation::default(), Evaluation::default()];
        let mut cur = 0;
        evaluate(&nu, &mut evals[cur]);
        self.newton_iterations += 1;
        let mut converged = false;
        for _ in 0..MAX_NEWTON {
            let e = &evals[cur];
            if e.residual.amax() < NEWTON_TOL {
                converged = true;
                break;
            }
            // The Jacobian of the residual: M − h Σ Jᵀ (∂f/∂u) J, with J = [I, −[a]×] the
            // point's velocity per body velocity, so Jᵀ D J = [[D, −D A], [A D, −A D A]],
            // A = [a]×.
            let mut jac = mass_matrix;
            for leg in 0..LEGS {
                for k in 0..POINTS {
                    let Some(p) = &candidates[leg][k] else { continue };
                    // a point out of contact adds nothing (its derivative is 0)
                    if e.normal_forces[leg][k] == 0.0 {
                        continue;
                    }
                    let d = e.derivatives[leg][k];
                    let a = skew(&p.arm);
                    let da = d * a;
                    let mut block = jac.fixed_view_mut::<3, 3>(0, 0);
                    block -= h * d;
                    let mut block = jac.fixed_view_mut::<3, 3>(0, 3);
                    block += h * da;
                    let mut block = jac.fixed_view_mut::<3, 3>(3, 0);
                    block -= h * (a * d);
                    let mut block = jac.fixed_view_mut::<3, 3>(3, 3);
                    block += h * (a * da);
                }
            }
            let Some(delta) = jac.lu().solve(&e.residual) else { break };
            // Backtracking on |residual|² (Armijo, halving down to 1/64): the contact law is
            // only piecewise smooth (contact on/off, stick/slip), and a full Newton step can
            // cycle between pieces (measured: 123 of 80 000 PD-walking steps stopped at
            // MAX_NEWTON without it, 18 with it).
            let merit = e.residual.norm_squared();
            let mut t = 1.0;
            loop {
                let next = nu - t * delta;
                let trial = &mut evals[1 - cur];
                evaluate(&next, trial);
                self.newton_iterations += 1;
                if trial.residual.norm_squared() <= (1.0 - 1e-4 * t) * merit || t < 1.0 / 64.0 {
                    nu = next;
                    cur = 1 - cur;
                    break;
                }
                t *= 0.5;
            }
        }
        if !converged {
            self.unconverged_steps += 1;
        }
        let Evaluation { forces, normal_forces, .. } = &evals[cur];
        // Momenta from the forces at the solution: exact balance of the impulses applied.
        let mut force = Vector3::zeros();
        let mut torque = Vector3::zeros();
        for leg in 0..LEGS {
            for k in 0..POINTS {
                if let Some(p) = &candidates[leg][k] {
                    force += forces[leg][k];
                    torque += p.arm.cross(&forces[leg][k]);
                }
            }
        }
        self.momentum = p0 + h * force;
        self.angular_momentum = h0 + h * torque;
        let w = nu.fixed_rows::<3>(3).into_owned();
        self.com += h * self.momentum / m;
        self.rotation = UnitQuaternion::from_scaled_axis(h * w) * self.rotation;
        self.rotation_matrix = self.rotation.to_rotation_matrix();
        self.update_velocities();
        self.measure(forces, normal_forces);
    }

    fn body_pose(&self) -> (Vector3<f64>, Rotation3<f64>) {
        let r = self.rotation_matrix;
        (self.com - r * self.config.com, r)
    }

    fn body_velocity(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.velocity, self.omega)
    }

    fn joint_states(&self) -> ([[f64; JOINTS]; LEGS], [[f64; JOINTS]; LEGS]) {
        (self.q, self.qd)
    }

    fn rotating_load_torques(&self) -> [f64; LEGS] {
        let (origin, r) = self.body_pose();
        std::array::from_fn(|leg| {
            let (o, axis) = self.config.rotating_axis[leg];
            let (o, axis) = (origin + r * o, r * axis);
            self.contacts[leg].iter().map(|c| (c.position - o).cross(&c.force).dot(&axis)).sum()
        })
    }

    fn contacts(&self, leg: usize) -> &[PointContact; POINTS] {
        &self.contacts[leg]
    }

    fn sole(&self, leg: usize) -> (Vector3<f64>, Vector3<f64>) {
        let states: [_; POINTS] = std::array::from_fn(|k| self.point_state(leg, k));
        let n = POINTS as f64;
        (states.iter().map(|s| s.0).sum::<Vector3<f64>>() / n, states.iter().map(|s| s.1).sum::<Vector3<f64>>() / n)
    }

    fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    fn total_inertia(&self) -> (f64, Matrix3<f64>) {
        (self.robot.mass, self.config.inertia)
    }
}
