//! HexapodPlant: the paper's six-legged robot (Sec. 2, Table 1) as an FMI model.
//!
//! Inputs are the 18 motor currents; outputs are what the robot's sensors (and a test bench)
//! can measure. The physics runs on a fixed grid of absolute time, t_k = t_start + k·physics.step
//! ([`fmi2_export::grid`]): any positive communication step is accepted, one that ends between
//! grid points advances to the last grid point it passes (the outputs are that point's) and
//! carries the rest, so the result never depends on how the importer splits time. Two engines move the robot ([`engine`]): the reduced floating-base
//! engine ([`reduced`], the default) and rapier3d's multibody ([`rapier`], the reference).

pub mod actuator;
pub mod engine;
pub mod rapier;
pub mod reduced;
pub mod terrain;

use fmi2_export::{
    DefaultExperiment, Dependencies, Environment, Grid, Lens, Log, Model, ModelError, ModelInfo, ModelResult,
    VariableTable, lens,
};
use hexapod_model::gait::{BodyPose, GaitParams, neutral_angles};
use hexapod_model::params::{ACTUATORS, Geometry, JOINT_LIMITS, JOINT_NAMES, JOINTS, LEGS};
use nalgebra::Vector3;

use actuator::JointActuator;
pub use engine::{ContactParams, Engine, InitialPose};
use terrain::{Bump, Terrain};

/// Which engine moves the robot (`physics.engine`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum EngineKind {
    /// The reduced floating-base engine ([`reduced::Reduced`]).
    Reduced = 1,
    /// rapier3d's multibody ([`rapier::World`]).
    Rapier = 2,
}

impl EngineKind {
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            1 => Some(Self::Reduced),
            2 => Some(Self::Rapier),
            _ => None,
        }
    }
}

/// The engine of a built plant.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
pub enum Physics {
    Reduced(Box<reduced::Reduced>),
    Rapier(Box<rapier::World>),
}

impl Physics {
    pub fn engine(&self) -> &dyn Engine {
        match self {
            Physics::Reduced(w) => w.as_ref(),
            Physics::Rapier(w) => w.as_ref(),
        }
    }

    fn engine_mut(&mut self) -> &mut dyn Engine {
        match self {
            Physics::Reduced(w) => w.as_mut(),
            Physics::Rapier(w) => w.as_mut(),
        }
    }
}

/// Parameters of the plant (all SI).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlantParams {
    /// Internal physics step, s.
    pub step: f64,
    /// The engine.
    pub engine: EngineKind,
    pub contact: ContactParams,
    pub bump_enabled: bool,
    pub bump: Bump,
    pub geometry: Geometry,
    pub initial: InitialPose,
    /// Whether the load slows the rotating links (off: the joints follow Eq. (1) alone).
    pub rotating_load: bool,
    /// Motor torque constant that turns a load torque into an equivalent current, N m/A
    /// (Table 2's K_t of the thigh drive; the paper gives none for the rotating links).
    pub motor_kt: f64,
}

impl Default for PlantParams {
    fn default() -> Self {
        Self {
            step: 5e-4,
            engine: EngineKind::Reduced,
            contact: ContactParams::default(),
            bump_enabled: false,
            bump: Bump { height: 0.05, start_y: 0.425, length: 0.7, width: 2.0 },
            geometry: Geometry::default(),
            initial: InitialPose { x: 0.0, y: 0.0, yaw: 0.0, angles: neutral_angles(&GaitParams::default()) },
            rotating_load: false,
            motor_kt: 6.92,
        }
    }
}

/// Everything the plant outputs, refreshed after initialisation and after every step.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlantOutputs {
    /// Joint angles (rad) and rates (rad/s) as the encoders measure them.
    pub angle: [[f64; JOINTS]; LEGS],
    pub rate: [[f64; JOINTS]; LEGS],
    /// CoG position (m) and velocity (m/s), world frame.
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    /// Yaw, pitch, roll (rad) and their rates (rad/s).
    pub yaw: f64,
    pub pitch: f64,
    pub roll: f64,
    pub yaw_rate: f64,
    pub pitch_rate: f64,
    pub roll_rate: f64,
    /// Foot normal forces (N), slip speeds (m/s), sole centres (m), penetrations (m).
    pub foot_force: [f64; LEGS],
    pub slip_speed: [f64; LEGS],
    pub sole: [Vector3<f64>; LEGS],
    pub penetration: [f64; LEGS],
}

/// A row of an output table: name, unit, description and the getter.
type OutputRow<T> = (&'static str, &'static str, &'static str, fn(&T) -> f64);
/// (min, max) of a parameter.
type Bounds = (f64, f64);

/// The plant model.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
pub struct Plant {
    pub params: PlantParams,
    /// Motor currents, A.
    pub current: [[f64; JOINTS]; LEGS],
    actuators: [[JointActuator; JOINTS]; LEGS],
    world: Option<Physics>,
    /// The physics grid, from the start time (built with the world).
    grid: Option<Grid>,
    pub out: PlantOutputs,
}

impl Plant {
    /// A plant with the given parameters, already initialised (for Rust tests and benches).
    pub fn initialized(params: PlantParams) -> Self {
        let mut p = Self::with_params(params);
        p.grid = Grid::new(0.0, p.params.step).ok();
        p.build();
        p
    }

    fn with_params(params: PlantParams) -> Self {
        Self {
            params,
            current: [[0.0; JOINTS]; LEGS],
            actuators: Default::default(),
            world: None,
            grid: None,
            out: PlantOutputs::default(),
        }
    }

    fn build(&mut self) {
        let p = &self.params;
        let terrain = Terrain { bump: p.bump_enabled.then_some(p.bump) };
        self.world = Some(match p.engine {
            EngineKind::Reduced => {
                Physics::Reduced(Box::new(reduced::Reduced::new(&p.geometry, &p.initial, p.contact, terrain, p.step)))
            }
            EngineKind::Rapier => {
                Physics::Rapier(Box::new(rapier::World::new(&p.geometry, &p.initial, p.contact, terrain, p.step)))
            }
        });
        for leg in 0..LEGS {
            for j in 0..JOINTS {
                self.actuators[leg][j] = JointActuator { angle: p.initial.angles[leg][j], rate: 0.0 };
            }
        }
        self.refresh_outputs();
    }

    /// The engine, once built.
    pub fn world(&self) -> Option<&dyn Engine> {
        self.world.as_ref().map(Physics::engine)
    }

    /// The engine's concrete type, once built.
    pub fn physics(&self) -> Option<&Physics> {
        self.world.as_ref()
    }

    /// Advances by `n` physics steps.
    pub fn advance(&mut self, n: usize) {
        let Some(world) = self.world.as_mut().map(Physics::engine_mut) else { return };
        let h = self.params.step;
        for _ in 0..n {
            let load = if self.params.rotating_load { world.rotating_load_torques() } else { [0.0; LEGS] };
            let mut targets = [[(0.0, 0.0); JOINTS]; LEGS];
            for leg in 0..LEGS {
                for j in 0..JOINTS {
                    let a = &mut self.actuators[leg][j];
                    let mut current = self.current[leg][j];
                    if j == 0 {
                        current += actuator::load_current(load[leg], a.rate, self.params.motor_kt);
                    }
                    a.advance(&ACTUATORS[j], current, h, JOINT_LIMITS[j]);
                    targets[leg][j] = (a.angle, a.rate);
                }
            }
            world.step(&targets);
        }
        self.refresh_outputs();
    }

    fn refresh_outputs(&mut self) {
        let Some(w) = self.world.as_ref().map(Physics::engine) else { return };
        let o = &mut self.out;
        (o.angle, o.rate) = w.joint_states();
        for leg in 0..LEGS {
            o.foot_force[leg] = w.foot_force(leg);
            o.slip_speed[leg] = w.slip_speed(leg);
            o.sole[leg] = w.sole(leg).0;
            o.penetration[leg] = w.foot_penetration(leg);
        }
        let (pos, rot) = w.body_pose();
        let (vel, omega) = w.body_velocity();
        o.position = pos;
        o.velocity = vel;
        let (yaw, pitch, roll) = BodyPose::angles_of(&rot);
        o.yaw = yaw;
        o.pitch = pitch;
        o.roll = roll;
        // Euler-angle rates from the body angular velocity: for the small angles of walking
        // the body-frame components are the rates (pitch about x, roll about −y, yaw about z).
        let wb = rot.transpose() * omega;
        o.pitch_rate = wb.x;
        o.roll_rate = -wb.y;
        o.yaw_rate = wb.z;
    }

    /// Physics steps whose contact solve did not converge (reduced engine; 0 for rapier).
    pub fn unconverged_steps(&self) -> u64 {
        match &self.world {
            Some(Physics::Reduced(w)) => w.unconverged_steps,
            _ => 0,
        }
    }

    fn all_finite(&self) -> bool {
        let o = &self.out;
        o.position.iter().chain(o.velocity.iter()).all(|v| v.is_finite())
            && o.angle.iter().flatten().all(|v| v.is_finite())
            && o.foot_force.iter().all(|v| v.is_finite())
    }
}

/// A setter of a fixed parameter with a positivity check.
fn positive(name: &'static str, v: f64) -> ModelResult<f64> {
    if v > 0.0 { Ok(v) } else { Err(ModelError::error(format!("{name} must be > 0, got {v}"))) }
}

impl Model for Plant {
    fn info() -> ModelInfo {
        ModelInfo {
            model_name: "HexapodPlant",
            model_identifier: "HexapodPlant",
            description: "Six-legged robot of the 6-DoF control paper (24.9 kg, 18 worm-gear joints, G(s) = b/(s(s+a))) simulated in rapier3d, with spring-damper foot contacts and Coulomb friction",
            author: "hexapod-fmu developers",
            version: env!("CARGO_PKG_VERSION"),
            copyright: "hexapod-fmu developers",
            license: "Apache-2.0",
            generation_tool: concat!("fmi2-export ", env!("CARGO_PKG_VERSION")),
            default_experiment: Some(DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 0.01 }),
            variable_step_size: true,
            dependencies: Dependencies::NONE,
        }
    }

    fn variables() -> VariableTable<Self> {
        let mut t = VariableTable::new();
        for leg in 0..LEGS {
            for j in 0..JOINTS {
                let n = format!("leg[{}].{}", leg + 1, JOINT_NAMES[j]);
                t.real(format!("{n}.current"), move |m: &Plant| m.current[leg][j])
                    .input()
                    .unit("A")
                    .min(-100.0)
                    .max(100.0)
                    .description(format!("motor current command of the {} joint of leg {}", JOINT_NAMES[j], leg + 1))
                    .set_real(move |m, v| {
                        m.current[leg][j] = v;
                        Ok(())
                    });
            }
        }
        for leg in 0..LEGS {
            for j in 0..JOINTS {
                let n = format!("leg[{}].{}", leg + 1, JOINT_NAMES[j]);
                t.real(format!("{n}.angle"), move |m: &Plant| m.out.angle[leg][j])
                    .output()
                    .unit("rad")
                    .description("joint angle (encoder)");
                t.real(format!("{n}.rate"), move |m: &Plant| m.out.rate[leg][j])
                    .output()
                    .unit("rad/s")
                    .description("joint rate");
            }
        }
        let body: [OutputRow<PlantOutputs>; 13] = [
            ("body.x", "m", "CoG x (world; right of the travel direction)", |o| o.position.x),
            ("body.y", "m", "CoG y (world; travel direction)", |o| o.position.y),
            ("body.z", "m", "CoG z (world)", |o| o.position.z),
            ("body.vx", "m/s", "CoG velocity x", |o| o.velocity.x),
            ("body.vy", "m/s", "CoG velocity y", |o| o.velocity.y),
            ("body.vz", "m/s", "CoG velocity z", |o| o.velocity.z),
            ("body.roll", "rad", "roll angle (positive: right side up)", |o| o.roll),
            ("body.pitch", "rad", "pitch angle (positive: front up)", |o| o.pitch),
            ("body.yaw", "rad", "yaw angle (positive: counter-clockwise seen from above)", |o| o.yaw),
            ("body.roll_rate", "rad/s", "roll rate", |o| o.roll_rate),
            ("body.pitch_rate", "rad/s", "pitch rate", |o| o.pitch_rate),
            ("body.yaw_rate", "rad/s", "yaw rate", |o| o.yaw_rate),
            (
                "body.height",
                "m",
                "body-height sensor: CoG height above the starting ground level z = 0 (see docs/decisions.md)",
                |o| o.position.z,
            ),
        ];
        for (name, unit, desc, f) in body {
            t.real(name, move |m: &Plant| f(&m.out)).output().unit(unit).description(desc);
        }
        for leg in 0..LEGS {
            let n = format!("leg[{}].foot", leg + 1);
            t.real(format!("{n}.force"), move |m: &Plant| m.out.foot_force[leg])
                .output()
                .unit("N")
                .description("contact normal force on the sole (sum of its four points)");
            t.real(format!("{n}.slip_speed"), move |m: &Plant| m.out.slip_speed[leg])
                .output()
                .unit("m/s")
                .description("tangential speed of the sole centre while in contact (0 in the air)");
            for (k, axis) in ["x", "y", "z"].into_iter().enumerate() {
                t.real(format!("{n}.{axis}"), move |m: &Plant| m.out.sole[leg][k])
                    .output()
                    .unit("m")
                    .description(format!("sole centre {axis} (world)"));
            }
            t.real(format!("{n}.penetration"), move |m: &Plant| m.out.penetration[leg])
                .output()
                .unit("m")
                .description("deepest contact point below the ground surface (0 when none)");
        }

        t.real("physics.step", |m: &Plant| m.params.step)
            .parameter()
            .unit("s")
            .min(1e-5)
            .max(1e-2)
            .description("internal physics step; the plant advances on the grid start time + k physics.step")
            .set_real(|m, v| {
                m.params.step = positive("physics.step", v)?;
                Ok(())
            });
        t.real("contact.stiffness", |m: &Plant| m.params.contact.stiffness)
            .parameter()
            .unit("N/m")
            .min(0.0)
            .max(1e9)
            .description("normal spring per contact point (4 per sole; paper: 1e5)")
            .set_real(|m, v| {
                m.params.contact.stiffness = positive("contact.stiffness", v)?;
                Ok(())
            });
        t.real("contact.damping", |m: &Plant| m.params.contact.damping)
            .parameter()
            .unit("N.s/m")
            .min(0.0)
            .max(1e8)
            .description("normal damper per contact point (paper: 1e4)")
            .set_real(|m, v| {
                m.params.contact.damping = v;
                Ok(())
            });
        t.real("contact.friction", |m: &Plant| m.params.contact.friction)
            .parameter()
            .unit("1")
            .min(0.0)
            .max(10.0)
            .description("Coulomb friction coefficient (paper: 0.35)")
            .set_real(|m, v| {
                m.params.contact.friction = v;
                Ok(())
            });
        t.real("contact.stick_damping", |m: &Plant| m.params.contact.stick_damping)
            .parameter()
            .unit("N.s/m")
            .min(0.0)
            .max(1e8)
            .description("tangential damping of a sticking point (creep speed = friction force / this)")
            .set_real(|m, v| {
                m.params.contact.stick_damping = positive("contact.stick_damping", v)?;
                Ok(())
            });
        t.boolean("terrain.bump.enabled", |m: &Plant| m.params.bump_enabled)
            .parameter()
            .description("put a box bump on the ground (Sec. 5.2)")
            .set_boolean(|m, v| {
                m.params.bump_enabled = v;
                Ok(())
            });
        // Ranges: docs/decisions.md, "Parameter ranges".
        let bump: [(&str, &str, Lens<Bump>, Bounds); 4] = [
            ("terrain.bump.height", "bump height (paper: 0.05)", lens!(Bump: height), (0.0, 0.5)),
            ("terrain.bump.start_y", "y of the bump's leading edge", lens!(Bump: start_y), (-100.0, 100.0)),
            ("terrain.bump.length", "bump extent along y", lens!(Bump: length), (0.0, 100.0)),
            ("terrain.bump.width", "bump extent along x, centred on x = 0", lens!(Bump: width), (0.0, 100.0)),
        ];
        for (name, desc, (get, field), (min, max)) in bump {
            t.real(name, move |m: &Plant| get(&m.params.bump))
                .parameter()
                .unit("m")
                .min(min)
                .max(max)
                .description(desc)
                .set_real(move |m, v| {
                    *field(&mut m.params.bump) = v;
                    Ok(())
                });
        }
        let geometry: [(&str, &str, Lens<Geometry>); 2] = [
            ("geometry.l1", "rotating-link length l_1 (blank in Table 1)", lens!(Geometry: l1)),
            ("geometry.lis", "knee offset l_is (blank in Table 1)", lens!(Geometry: lis)),
        ];
        for (name, desc, (get, field)) in geometry {
            t.real(name, move |m: &Plant| get(&m.params.geometry))
                .parameter()
                .unit("m")
                .min(0.0)
                .max(1.0)
                .description(desc)
                .set_real(move |m, v| {
                    *field(&mut m.params.geometry) = v;
                    Ok(())
                });
        }
        let initial: [(&str, &str, &str, Lens<InitialPose>, f64); 3] = [
            ("initial.x", "m", "initial CoG x", lens!(InitialPose: x), 1e3),
            ("initial.y", "m", "initial CoG y", lens!(InitialPose: y), 1e3),
            ("initial.yaw", "rad", "initial yaw", lens!(InitialPose: yaw), std::f64::consts::PI),
        ];
        for (name, unit, desc, (get, field), bound) in initial {
            t.real(name, move |m: &Plant| get(&m.params.initial))
                .parameter()
                .unit(unit)
                .min(-bound)
                .max(bound)
                .description(desc)
                .set_real(move |m, v| {
                    *field(&mut m.params.initial) = v;
                    Ok(())
                });
        }
        for leg in 0..LEGS {
            for j in 0..JOINTS {
                t.real(format!("leg[{}].{}.initial_angle", leg + 1, JOINT_NAMES[j]), move |m: &Plant| {
                    m.params.initial.angles[leg][j]
                })
                .parameter()
                .unit("rad")
                .min(-JOINT_LIMITS[j])
                .max(JOINT_LIMITS[j])
                .description("initial joint angle (the body is placed so that the feet carry its weight)")
                .set_real(move |m, v| {
                    m.params.initial.angles[leg][j] = v;
                    Ok(())
                });
            }
        }
        // Appended at the end, so the value references of the earlier variables stay as they were.
        t.boolean("actuator.rotating_load", |m: &Plant| m.params.rotating_load)
            .parameter()
            .description("the ground's torque slows a rotating link that moves against it (never back-drives it); off: Eq. (1) alone")
            .set_boolean(|m, v| {
                m.params.rotating_load = v;
                Ok(())
            });
        t.real("actuator.Kt", |m: &Plant| m.params.motor_kt)
            .parameter()
            .unit("N.m/A")
            .min(0.0)
            .max(100.0)
            .description("motor torque constant for actuator.rotating_load (Table 2's K_t: 6.92)")
            .set_real(|m, v| {
                m.params.motor_kt = positive("actuator.Kt", v)?;
                Ok(())
            });
        t.integer("physics.engine", |m: &Plant| m.params.engine as i32)
            .parameter()
            .min(1.0)
            .max(2.0)
            .description(
                "physics engine: 1 = reduced floating-base engine (default), 2 = rapier3d multibody (the reference)",
            )
            .set_integer(|m, v| {
                m.params.engine = EngineKind::from_code(v).ok_or_else(|| {
                    ModelError::error(format!("physics.engine must be 1 (reduced) or 2 (rapier), got {v}"))
                })?;
                Ok(())
            });
        t
    }

    fn new(_env: &Environment) -> ModelResult<Self> {
        Ok(Self::with_params(PlantParams::default()))
    }

    fn initialize(&mut self, start_time: f64, log: &mut Log) -> ModelResult {
        self.grid = Some(Grid::new(start_time, self.params.step)?);
        self.build();
        if !self.all_finite() {
            return Err(ModelError::error("the initial state is not finite"));
        }
        log.info(format!(
            "plant built: physics step {} s, contact k = {} N/m, c = {} N s/m, mu = {}",
            self.params.step, self.params.contact.stiffness, self.params.contact.damping, self.params.contact.friction
        ));
        Ok(())
    }

    /// The whole model through serde (postcard), for fmi2SerializeFMUstate.
    fn serialize(&self) -> Option<ModelResult<Vec<u8>>> {
        Some(fmi2_export::state::encode(self))
    }

    fn deserialize(bytes: &[u8]) -> ModelResult<Self> {
        fmi2_export::state::decode(bytes)
    }

    fn do_step(&mut self, time: f64, step: f64, log: &mut Log) -> ModelResult {
        let grid = self.grid.as_mut().ok_or_else(|| ModelError::error("the plant is not initialised"))?;
        let steps = grid.reached(time + step)?.count();
        let unconverged = self.unconverged_steps();
        self.advance(steps);
        if !self.all_finite() {
            return Err(ModelError::error("the physics diverged (non-finite state)"));
        }
        let more = self.unconverged_steps() - unconverged;
        if more > 0 {
            log.info(format!(
                "t = {time} s: the reduced engine's contact solve stopped short of its tolerance in {more} physics step(s) \
                 ({} so far)",
                self.unconverged_steps()
            ));
        }
        Ok(())
    }
}
