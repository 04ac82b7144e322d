//! The contact model behaves as the paper's: static sinking = weight / Σk, no bounce.

use hexapod_model::params::{GRAVITY, LEGS, TOTAL_MASS};
use hexapod_plant::{EngineKind, Plant, PlantParams};

#[test]
fn standing_sinks_by_weight_over_total_stiffness_without_bounce() {
    let mut plant = Plant::initialized(PlantParams::default());
    let z0 = plant.out.position.z;
    let mut zs = Vec::new();
    for _ in 0..200 {
        plant.advance(10);
        zs.push(plant.out.position.z);
    }
    let k_total = 24.0 * plant.params.contact.stiffness;
    let expected = TOTAL_MASS * GRAVITY / k_total;
    let mean_pen: f64 = plant.out.penetration.iter().sum::<f64>() / LEGS as f64;
    let force: f64 = plant.out.foot_force.iter().sum();
    eprintln!("z0 {z0} z_end {} sink {mean_pen} expected {expected} force {force}", zs.last().unwrap());
    eprintln!("pitch {} roll {} yaw {}", plant.out.pitch, plant.out.roll, plant.out.yaw);
    assert!((mean_pen - expected).abs() < 0.1 * expected, "sinking {mean_pen} m, expected {expected} m");
    assert!((force - TOTAL_MASS * GRAVITY).abs() < 0.01 * TOTAL_MASS * GRAVITY, "total force {force} N");
    let span = zs[50..].iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - zs[50..].iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(span < 1e-5, "height moves by {span} m while standing");
}

#[test]
fn the_plant_has_the_papers_mass_and_a_physically_valid_inertia() {
    let mut plant = Plant::initialized(PlantParams::default());
    plant.advance(1); // rapier computes the mass properties in its first step
    let (mass, inertia) = plant.world().unwrap().total_inertia();
    assert!((mass - TOTAL_MASS).abs() < 1e-9, "total mass {mass} kg");
    let eig = inertia.symmetric_eigen().eigenvalues;
    eprintln!("whole-robot inertia at the neutral stance (body frame):\n{inertia:.4}");
    for k in 0..3 {
        let others = eig[(k + 1) % 3] + eig[(k + 2) % 3];
        assert!(eig[k] <= others + 1e-9, "triangle inequality violated: {eig:?}");
    }
    // The body link itself uses Table 1's pitch and roll inertia.
    assert!(inertia[(0, 0)] > hexapod_model::params::I_PITCH);
}

#[test]
fn before_the_first_step_each_engine_outputs_the_standing_robots_forces() {
    // The outputs at t = 0 are the standing robot's (the springs carry the weight at the
    // constructed sinking), not "no step yet": Σ sole force = weight to 1e-9 relative (ours:
    // both engines build the sinking as weight / Σk exactly), every foot loaded and sunk.
    for engine in [EngineKind::Reduced, EngineKind::Rapier] {
        let plant = Plant::initialized(PlantParams { engine, ..PlantParams::default() });
        let force: f64 = plant.out.foot_force.iter().sum();
        let weight = TOTAL_MASS * GRAVITY;
        assert!((force - weight).abs() < 1e-9 * weight, "{engine:?}: Σ force at t = 0 is {force} N");
        let sink = weight / (24.0 * plant.params.contact.stiffness);
        for leg in 0..LEGS {
            let pen = plant.out.penetration[leg];
            assert!((pen - sink).abs() < 1e-9, "{engine:?}: leg {leg} sinks {pen} m at t = 0, expected {sink} m");
        }
    }
}
