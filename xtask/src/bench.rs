//! Speed figures (printed, never asserted): the plant's real-time factor standing and
//! walking, and the controller's time per step. Both models are driven in-process through
//! the same `Model` hooks the FMI layer calls, so the figures exclude the importer.

use std::time::{Duration, Instant};

use fmi2_export::{Environment, Log, Model};
use hexapod_controller::Controller;
use hexapod_model::params::{JOINTS, LEGS};
use hexapod_plant::{EngineKind, Plant};

const STEP: f64 = 0.01;
/// Timed runs of each case; the figures are the best run's.
const RUNS: usize = 3;

fn connect(plant: &Plant, controller: &mut Controller) {
    let (o, i) = (&plant.out, &mut controller.inputs);
    i.angle = o.angle;
    i.pitch = o.pitch;
    i.roll = o.roll;
    i.height = o.position.z;
    i.x = o.position.x;
    i.y = o.position.y;
    i.yaw = o.yaw;
    i.foot_force = o.foot_force;
}

fn feed(controller: &Controller, plant: &mut Plant) {
    for leg in 0..LEGS {
        for j in 0..JOINTS {
            plant.current[leg][j] = controller.out.current[leg][j];
        }
    }
}

struct Figures {
    simulated: f64,
    /// The physics step, s.
    step: f64,
    /// Contact-force evaluations (Newton iterations and line-search trials) per physics step
    /// (reduced engine), 0 for rapier.
    newton_per_step: f64,
    /// Physics steps whose contact solve stopped short of its tolerance (reduced engine).
    unconverged: u64,
    plant: Duration,
    controller_steps: Vec<Duration>,
}

/// Sets a plant parameter from `NAME=VALUE`, with the checks an importer's set call gets.
fn set_parameter(plant: &mut Plant, assignment: &str) -> Result<(), String> {
    let (name, value) = assignment.split_once('=').ok_or_else(|| format!("--set {assignment}: expected NAME=VALUE"))?;
    if name == "physics.engine" {
        return Err(format!("--set {assignment}: the bench runs each engine; choose one with --engine"));
    }
    fmi2_export::set_by_name(&Plant::variables(), plant, name, value).map_err(|e| format!("--set {assignment}: {e}"))
}

fn cosimulate(engine: EngineKind, cycles: i32, seconds: f64, sets: &[String]) -> Result<Figures, String> {
    let env = Environment::default();
    let mut log = Log::default();
    let mut plant = Plant::new(&env).map_err(|e| e.to_string())?;
    let mut controller = Controller::new(&env).map_err(|e| e.to_string())?;
    controller.params.gait.cycles = cycles as u32;
    for assignment in sets {
        set_parameter(&mut plant, assignment)?;
    }
    plant.params.engine = engine;
    plant.initialize(0.0, &mut log).map_err(|e| e.to_string())?;
    controller.initialize(0.0, &mut log).map_err(|e| e.to_string())?;
    let n = (seconds / STEP).round() as usize;
    let mut figures = Figures {
        simulated: seconds,
        step: plant.params.step,
        newton_per_step: 0.0,
        unconverged: 0,
        plant: Duration::ZERO,
        controller_steps: Vec::with_capacity(n),
    };
    for k in 0..n {
        let t = k as f64 * STEP;
        connect(&plant, &mut controller);
        feed(&controller, &mut plant);
        let c0 = Instant::now();
        controller.do_step(t, STEP, &mut log).map_err(|e| e.to_string())?;
        figures.controller_steps.push(c0.elapsed());
        let p0 = Instant::now();
        plant.do_step(t, STEP, &mut log).map_err(|e| e.to_string())?;
        figures.plant += p0.elapsed();
    }
    figures.newton_per_step = plant.newton_iterations() as f64 / (seconds / figures.step).round();
    figures.unconverged = plant.unconverged_steps();
    Ok(figures)
}

/// The figures of every engine, or of `only` ("reduced", "rapier"), with the plant parameters
/// `sets` (NAME=VALUE) changed from their defaults.
pub fn run(only: Option<&str>, sets: &[String]) -> Result<(), String> {
    if cfg!(debug_assertions) {
        println!("note: a debug build; run `cargo xtask bench` (a release build) for real figures");
    }
    println!("the plant's default physics step, communication step {STEP} s, one core, best of {RUNS} runs");
    if !sets.is_empty() {
        println!("plant parameters set: {}", sets.join(", "));
    }
    for (engine, label, cycles, seconds) in [
        (EngineKind::Reduced, "reduced: standing", 0, 10.0),
        (EngineKind::Reduced, "reduced: walking (PD)", 4, 40.0),
        (EngineKind::Rapier, "rapier: standing", 0, 10.0),
        (EngineKind::Rapier, "rapier: walking (PD)", 4, 40.0),
    ] {
        if only.is_some_and(|o| !label.starts_with(o)) {
            continue;
        }
        // best of RUNS (the least plant time): the VM's spread between runs is up to 1.7x
        let mut f = cosimulate(engine, cycles, seconds, sets)?;
        for _ in 1..RUNS {
            let g = cosimulate(engine, cycles, seconds, sets)?;
            if g.plant < f.plant {
                f = g;
            }
        }
        let rtf = f.simulated / f.plant.as_secs_f64();
        f.controller_steps.sort();
        let median = f.controller_steps[f.controller_steps.len() / 2];
        let p99 = f.controller_steps[f.controller_steps.len() * 99 / 100];
        let newton = if f.newton_per_step > 0.0 {
            format!(", {:.2} force evaluations per step ({} steps unconverged)", f.newton_per_step, f.unconverged)
        } else {
            String::new()
        };
        println!(
            "{label:24} plant (step {:.2} ms): {:6.2} s wall for {:5.1} s simulated = {rtf:5.1}x real time{newton}; controller doStep median {:6.1} us, p99 {:6.1} us",
            f.step * 1e3,
            f.plant.as_secs_f64(),
            f.simulated,
            median.as_secs_f64() * 1e6,
            p99.as_secs_f64() * 1e6
        );
    }
    Ok(())
}
