//! The load on the rotating links (`actuator.rotating_load`) and the friction under a sweeping
//! foot (`contact.friction`), in each engine: their sign and their effect.
//!
//! The robot stands on all six feet while leg I's rotating link is driven at a constant current
//! and the other joints get none (their worm gears hold them). Leg I's foot must then slide
//! over the ground, and the friction there resists the sweep.

use hexapod_plant::{EngineKind, Plant, PlantParams};

const CURRENT: f64 = 0.5; // A on leg I's rotating link
const SECONDS: f64 = 0.5; // of sweep
const ENGINES: [EngineKind; 2] = [EngineKind::Reduced, EngineKind::Rapier];

/// Leg I's rotating angle after the sweep (rad), and the sweep's mean load power τ·θ̇ (W).
fn sweep(params: PlantParams) -> (f64, f64) {
    let mut plant = Plant::initialized(params);
    let h = plant.params.step;
    let steps = |s: f64| (s / h).round() as usize;
    plant.advance(steps(0.2)); // settle on the ground
    let start = plant.out.angle[0][0];
    plant.current[0][0] = CURRENT;
    let n = steps(SECONDS);
    let mut power = 0.0;
    for _ in 0..n {
        plant.advance(1);
        let tau = plant.world().unwrap().rotating_load_torques()[0];
        power += tau * plant.out.rate[0][0] / n as f64;
    }
    (plant.out.angle[0][0] - start, power)
}

#[test]
fn the_ground_resists_a_rotating_link_that_sweeps_its_foot() {
    for engine in ENGINES {
        let (swept, power) = sweep(PlantParams { engine, ..PlantParams::default() });
        eprintln!("{engine:?}, kinematic joint: swept {swept:.4} rad, mean load power {power:.4} W");
        assert!(swept > 0.01, "{engine:?}: the link did not move: {swept} rad");
        // The friction takes energy out of the moving leg: its torque opposes the motion.
        assert!(power < -1e-3, "{engine:?}: mean load power {power} W: the ground does not resist the sweep");
    }
}

#[test]
fn a_frictionless_ground_does_not_resist_the_sweep() {
    // Criterion (ours): with contact.friction = 0 the ground pushes only along its normal, which
    // a sweep about the (vertical) rotating axis moves across: the load power is below 5 % of
    // that with the paper's friction (the normal spring-damper works only through the small
    // vertical motion of the sole as the body tilts).
    for engine in ENGINES {
        let base = PlantParams { engine, ..PlantParams::default() };
        let (_, with) = sweep(base.clone());
        let mut frictionless = base;
        frictionless.contact.friction = 0.0;
        let (swept, without) = sweep(frictionless);
        eprintln!(
            "{engine:?}: load power {with:.4} W with mu = 0.35, {without:.2e} W with mu = 0 (swept {swept:.4} rad)"
        );
        assert!(without.abs() < 0.05 * with.abs(), "{engine:?}: {without} W without friction vs {with} W with it");
    }
}

#[test]
fn a_loaded_rotating_link_sweeps_less_for_the_same_current() {
    for engine in ENGINES {
        let (free, _) = sweep(PlantParams { engine, ..PlantParams::default() });
        let (loaded, power) = sweep(PlantParams { engine, rotating_load: true, ..PlantParams::default() });
        eprintln!(
            "{engine:?}: swept {free:.4} rad with the joint alone, {loaded:.3e} rad with the load (power {power:.4} W)"
        );
        assert!(loaded > 0.0 && loaded < 0.9 * free, "{engine:?}: loaded {loaded} rad vs free {free} rad");
    }
}
