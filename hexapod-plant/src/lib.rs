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
    DefaultExperiment, Dependencies, Environment, Grid, Log, Model, ModelError, ModelInfo, ModelResult, Scalar,
    VariableTable, Variables, checks,
};
use hexapod_model::bodies::Payload;
use hexapod_model::gait::{BodyPose, GaitParams, neutral_angles};
use hexapod_model::params::{ACTUATORS, Geometry, JOINT_LIMITS, JOINT_NAMES, JOINTS, LEG_LABELS, LEGS};
use nalgebra::Vector3;

use actuator::JointActuator;
pub use engine::{ContactParams, Engine, InitialPose, Setup};
use terrain::{Bump, Terrain};

/// Which engine moves the robot (`physics.engine`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum EngineKind {
    /// The reduced floating-base engine ([`reduced::Reduced`]).
    Reduced = 1,
    /// rapier3d's multibody ([`rapier::World`]).
    Rapier = 2,
}

impl Scalar for EngineKind {
    type Fmi = i32;
    fn to_fmi(&self) -> i32 {
        *self as i32
    }
    fn from_fmi(code: i32) -> Result<Self, String> {
        match code {
            1 => Ok(Self::Reduced),
            2 => Ok(Self::Rapier),
            _ => Err("must be 1 (reduced) or 2 (rapier)".to_string()),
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

/// Parameters of the plant (all SI). Ranges: docs/decisions.md, "Parameter ranges".
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, Variables)]
pub struct PlantParams {
    /// Internal physics step, s.
    #[fmi(parameter, name = "physics.step", unit = "s", min = 1e-5, max = 1e-2, check = checks::positive,
          description = "internal physics step; the plant advances on the grid start time + k physics.step")]
    pub step: f64,
    #[fmi(parameter, name = "contact.stiffness", path = stiffness, unit = "N/m", min = 0.0, max = 1e9,
          check = checks::positive, description = "normal spring per contact point (4 per sole; paper: 1e5)")]
    #[fmi(parameter, name = "contact.damping", path = damping, unit = "N.s/m", min = 0.0, max = 1e8,
          description = "normal damper per contact point (paper: 1e4)")]
    #[fmi(parameter, name = "contact.friction", path = friction, unit = "1", min = 0.0, max = 10.0,
          description = "Coulomb friction coefficient (paper: 0.35)")]
    #[fmi(parameter, name = "contact.stick_damping", path = stick_damping, unit = "N.s/m", min = 0.0, max = 1e8,
          check = checks::positive,
          description = "tangential damping of a sticking point (creep speed = friction force / this)")]
    #[fmi(parameter, name = "contact.damping_depth", path = damping_depth, unit = "m", min = 0.0, max = 1e-2,
          description = "penetration over which the normal damper ramps in (cubic step, as the IMPACT contact function; 1e-6 lets the contact solve converge at slow landings); 0, the default: the literal law, whose force jumps by c|v| at the surface")]
    pub contact: ContactParams,
    #[fmi(parameter, name = "terrain.bump.enabled", description = "put a box bump on the ground (Sec. 5.2)")]
    pub bump_enabled: bool,
    #[fmi(parameter, name = "terrain.bump.height", path = height, unit = "m", min = 0.0, max = 0.5,
          description = "bump height (paper: 0.05)")]
    #[fmi(parameter, name = "terrain.bump.start_y", path = start_y, unit = "m", min = -100.0, max = 100.0,
          description = "y of the bump's leading edge")]
    #[fmi(parameter, name = "terrain.bump.length", path = length, unit = "m", min = 0.0, max = 100.0,
          description = "bump extent along y")]
    #[fmi(parameter, name = "terrain.bump.width", path = width, unit = "m", min = 0.0, max = 100.0,
          description = "bump extent along x, centred on x = 0")]
    pub bump: Bump,
    #[fmi(parameter, name = "geometry.l1", path = l1, unit = "m", min = 0.0, max = 1.0,
          description = "rotating-link length l_1 (blank in Table 1)")]
    #[fmi(parameter, name = "geometry.lis", path = lis, unit = "m", min = 0.0, max = 1.0,
          description = "knee offset l_is (blank in Table 1)")]
    pub geometry: Geometry,
    #[fmi(parameter, name = "initial.x", path = x, unit = "m", min = -1e3, max = 1e3, description = "initial CoG x")]
    #[fmi(parameter, name = "initial.y", path = y, unit = "m", min = -1e3, max = 1e3, description = "initial CoG y")]
    #[fmi(parameter, name = "initial.yaw", path = yaw, unit = "rad", min = -std::f64::consts::PI,
          max = std::f64::consts::PI, description = "initial yaw")]
    #[fmi(parameter, name = "leg[{leg}].{joint}.initial_angle", path = angles, index(leg = LEG_LABELS, joint = JOINT_NAMES),
          unit = "rad", min = -JOINT_LIMITS[joint], max = JOINT_LIMITS[joint],
          description = "initial joint angle (the body is placed so that the feet carry its weight)")]
    pub initial: InitialPose,
    /// Whether the load slows the rotating links (off: the joints follow Eq. (1) alone).
    #[fmi(
        parameter,
        name = "actuator.rotating_load",
        description = "the ground's torque slows a rotating link that moves against it (never back-drives it); off: Eq. (1) alone"
    )]
    pub rotating_load: bool,
    /// Motor torque constant that turns a load torque into an equivalent current, N m/A
    /// (Table 2's K_t of the thigh drive; the paper gives none for the rotating links).
    #[fmi(parameter, name = "actuator.Kt", unit = "N.m/A", min = 0.0, max = 100.0, check = checks::positive,
          description = "motor torque constant for actuator.rotating_load (Table 2's K_t: 6.92)")]
    pub motor_kt: f64,
    /// The engine.
    #[fmi(
        parameter,
        name = "physics.engine",
        min = 1,
        max = 2,
        description = "physics engine: 1 = reduced floating-base engine (default), 2 = rapier3d multibody (the reference)"
    )]
    pub engine: EngineKind,
    /// A payload on the body (not in the paper; the controller does not know it).
    #[fmi(parameter, name = "payload.mass", path = mass, unit = "kg", min = 0.0, max = 50.0,
          description = "payload carried rigidly on the body, a point mass (0: none; the controller is not told)")]
    #[fmi(parameter, name = "payload.x", path = x, unit = "m", min = -0.3, max = 0.3,
          description = "payload position along the body's x axis (to the right), from the body's CoG")]
    #[fmi(parameter, name = "payload.y", path = y, unit = "m", min = -0.3, max = 0.3,
          description = "payload position along the body's y axis (forward), from the body's CoG")]
    #[fmi(parameter, name = "payload.z", path = z, unit = "m", min = -0.3, max = 0.3,
          description = "payload position along the body's z axis (up), from the body's CoG")]
    pub payload: Payload,
}

impl Default for PlantParams {
    fn default() -> Self {
        Self {
            step: 1e-3,
            contact: ContactParams::default(),
            bump_enabled: false,
            bump: Bump { height: 0.05, start_y: 0.425, length: 0.7, width: 2.0 },
            geometry: Geometry::default(),
            initial: InitialPose { x: 0.0, y: 0.0, yaw: 0.0, angles: neutral_angles(&GaitParams::default()) },
            rotating_load: false,
            motor_kt: 6.92,
            engine: EngineKind::Reduced,
            payload: Payload::default(),
        }
    }
}

impl PlantParams {
    /// What the engine is built from.
    pub fn setup(&self) -> Setup {
        Setup {
            geometry: self.geometry,
            payload: self.payload,
            pose: self.initial,
            contact: self.contact,
            terrain: Terrain { bump: self.bump_enabled.then_some(self.bump) },
            step: self.step,
        }
    }
}

/// Everything the plant outputs, refreshed after initialisation and after every step.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize, Variables)]
pub struct PlantOutputs {
    /// Joint angles (rad) and rates (rad/s) as the encoders measure them.
    #[fmi(output, group = "joint", name = "leg[{leg}].{joint}.angle", index(leg = LEG_LABELS, joint = JOINT_NAMES),
          unit = "rad", description = "joint angle (encoder)")]
    pub angle: [[f64; JOINTS]; LEGS],
    #[fmi(output, group = "joint", name = "leg[{leg}].{joint}.rate", index(leg = LEG_LABELS, joint = JOINT_NAMES),
          unit = "rad/s", description = "joint rate")]
    pub rate: [[f64; JOINTS]; LEGS],
    /// CoG position (m) and velocity (m/s), world frame.
    #[fmi(output, name = "body.x", path = x, unit = "m", description = "CoG x (world; right of the travel direction)")]
    #[fmi(output, name = "body.y", path = y, unit = "m", description = "CoG y (world; travel direction)")]
    #[fmi(output, name = "body.z", path = z, unit = "m", description = "CoG z (world)")]
    pub position: Vector3<f64>,
    #[fmi(output, name = "body.vx", path = x, unit = "m/s", description = "CoG velocity x")]
    #[fmi(output, name = "body.vy", path = y, unit = "m/s", description = "CoG velocity y")]
    #[fmi(output, name = "body.vz", path = z, unit = "m/s", description = "CoG velocity z")]
    pub velocity: Vector3<f64>,
    /// Roll, pitch, yaw (rad) and their rates (rad/s).
    #[fmi(output, name = "body.roll", unit = "rad", description = "roll angle (positive: right side up)")]
    pub roll: f64,
    #[fmi(output, name = "body.pitch", unit = "rad", description = "pitch angle (positive: front up)")]
    pub pitch: f64,
    #[fmi(
        output,
        name = "body.yaw",
        unit = "rad",
        description = "yaw angle (positive: counter-clockwise seen from above)"
    )]
    pub yaw: f64,
    #[fmi(output, name = "body.roll_rate", unit = "rad/s", description = "roll rate")]
    pub roll_rate: f64,
    #[fmi(output, name = "body.pitch_rate", unit = "rad/s", description = "pitch rate")]
    pub pitch_rate: f64,
    #[fmi(output, name = "body.yaw_rate", unit = "rad/s", description = "yaw rate")]
    pub yaw_rate: f64,
    /// The body-height sensor, m.
    #[fmi(
        output,
        name = "body.height",
        unit = "m",
        description = "body-height sensor: CoG height above the starting ground level z = 0 (see docs/decisions.md)"
    )]
    pub height: f64,
    /// Foot normal forces (N), slip speeds (m/s), sole centres (m), penetrations (m).
    #[fmi(output, group = "foot", name = "leg[{leg}].foot.force", index(leg = LEG_LABELS), unit = "N",
          description = "contact normal force on the sole (sum of its four points)")]
    pub foot_force: [f64; LEGS],
    #[fmi(output, group = "foot", name = "leg[{leg}].foot.slip_speed", index(leg = LEG_LABELS), unit = "m/s",
          description = "tangential speed of the sole centre while in contact (0 in the air)")]
    pub slip_speed: [f64; LEGS],
    #[fmi(output, group = "foot", name = "leg[{leg}].foot.{axis}", index(leg = LEG_LABELS, axis = AXES), unit = "m",
          description = "sole centre {axis} (world)")]
    pub sole: [Vector3<f64>; LEGS],
    #[fmi(output, group = "foot", name = "leg[{leg}].foot.penetration", index(leg = LEG_LABELS), unit = "m",
          description = "deepest contact point below the ground surface (0 when none)")]
    pub penetration: [f64; LEGS],
}

/// Axis labels of vectors in variable names.
const AXES: [&str; 3] = ["x", "y", "z"];

/// The plant model: its inputs, outputs and parameters declare its FMI variables (in this
/// order of value references).
#[derive(Clone, serde::Serialize, serde::Deserialize, Variables)]
pub struct Plant {
    /// Motor currents, A.
    #[fmi(input, name = "leg[{leg}].{joint}.current", index(leg = LEG_LABELS, joint = JOINT_NAMES), unit = "A",
          min = -100.0, max = 100.0, description = "motor current command of the {joint} joint of leg {leg}")]
    pub current: [[f64; JOINTS]; LEGS],
    #[fmi(flatten)]
    pub out: PlantOutputs,
    #[fmi(flatten)]
    pub params: PlantParams,
    actuators: [[JointActuator; JOINTS]; LEGS],
    world: Option<Physics>,
    /// The physics grid, from the start time (built with the world).
    grid: Option<Grid>,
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
        let setup = p.setup();
        self.world = Some(match p.engine {
            EngineKind::Reduced => Physics::Reduced(Box::new(reduced::Reduced::new(&setup))),
            EngineKind::Rapier => Physics::Rapier(Box::new(rapier::World::new(&setup))),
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
        o.height = pos.z;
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

    /// Contact-force evaluations of the contact solve (Newton iterations and line-search
    /// trials) over all physics steps (reduced engine; 0 for rapier): a cost figure for the
    /// benchmark.
    pub fn newton_iterations(&self) -> u64 {
        match &self.world {
            Some(Physics::Reduced(w)) => w.newton_iterations,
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

impl Model for Plant {
    fn info() -> ModelInfo {
        ModelInfo {
            model_name: "HexapodPlant",
            model_identifier: "HexapodPlant",
            description: "Six-legged robot of the 6-DoF control paper (24.9 kg, 18 worm-gear joints, G(s) = b/(s(s+a))) moved by a reduced floating-base engine (the default) or rapier3d, with spring-damper foot contacts and Coulomb friction",
            package: fmi2_export::package!(),
            default_experiment: Some(DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 0.01 }),
            variable_step_size: true,
            dependencies: Dependencies::NONE,
        }
    }

    fn variables() -> VariableTable<Self> {
        VariableTable::declared()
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
            "plant built: {:?} engine, physics step {} s, contact k = {} N/m, c = {} N s/m (ramped in over {} m), mu = {}",
            self.params.engine,
            self.params.step,
            self.params.contact.stiffness,
            self.params.contact.damping,
            self.params.contact.damping_depth,
            self.params.contact.friction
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
