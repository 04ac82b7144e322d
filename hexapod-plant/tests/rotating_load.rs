//! The load on the rotating links (`actuator.rotating_load`): its sign and its effect.
//!
//! The robot stands on all six feet while leg I's rotating link is driven at a constant current
//! and the other joints get none (their worm gears hold them). Leg I's foot must then slide
//! over the ground, and the friction there resists the sweep.

use hexapod_plant::{Plant, PlantParams};

const CURRENT: f64 = 0.5; // A on leg I's rotating link
const STEPS: usize = 500; // of 1 ms

/// Leg I's rotating angle after the sweep (rad), and the sweep's mean load power τ·θ̇ (W).
fn sweep(rotating_load: bool) -> (f64, f64) {
    let mut plant = Plant::initialized(PlantParams { rotating_load, step: 1e-3, ..PlantParams::default() });
    plant.advance(200); // settle on the ground
    let start = plant.out.angle[0][0];
    plant.current[0][0] = CURRENT;
    let mut power = 0.0;
    for _ in 0..STEPS {
        plant.advance(1);
        let tau = plant.world().unwrap().rotating_load_torques()[0];
        power += tau * plant.out.rate[0][0] / STEPS as f64;
    }
    (plant.out.angle[0][0] - start, power)
}

#[test]
fn the_ground_resists_a_rotating_link_that_sweeps_its_foot() {
    let (swept, power) = sweep(false);
    eprintln!("kinematic joint: swept {swept:.4} rad, mean load power {power:.4} W");
    assert!(swept > 0.01, "the link did not move: {swept} rad");
    // The friction takes energy out of the moving leg: its torque opposes the motion.
    assert!(power < -1e-3, "mean load power {power} W: the ground does not resist the sweep");
}

#[test]
fn a_loaded_rotating_link_sweeps_less_for_the_same_current() {
    let (free, _) = sweep(false);
    let (loaded, power) = sweep(true);
    eprintln!("swept {free:.4} rad with the joint alone, {loaded:.4} rad with the load (power {power:.4} W)");
    assert!(loaded > 0.0 && loaded < 0.9 * free, "loaded {loaded} rad vs free {free} rad");
}
