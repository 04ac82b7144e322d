//! The reference engine (rapier) in free flight with the legs swinging, against the reduced
//! engine, whose free flight conserves the momenta exactly (tests/reduced.rs).
//!
//! Setting a kinematic joint's rate in rapier moves the links and nothing else; without the
//! reaction on the floating body (`World::reaction_to_rates`) the robot's angular momentum
//! about its CoM grew to 0.47 N m s in 1 s of this test and the body's rates differed from the
//! reduced engine's by 0.35 rad/s (measured 2026-12-24; docs/decisions.md, "Plant engines").
//!
//! Criterion (the cross-validation's resolution for angles, 1 mrad, tests/test_engines.py; not
//! taken from this test's result): over 1 s of free flight the two engines' body orientations
//! differ by less than 1 mrad, at 1 ms and at 0.25 ms.

mod common;
use common::swinging;

use hexapod_plant::PlantParams;
use hexapod_plant::engine::{Engine, InitialPose, Setup};
use hexapod_plant::rapier::World;
use hexapod_plant::reduced::Reduced;
use hexapod_plant::terrain::Terrain;
use nalgebra::Vector3;

/// Largest angle between the two engines' body orientations (rad) and largest |ω| (rad/s)
/// over 1 s of free flight at the step `h`.
fn apart(h: f64) -> (f64, f64) {
    let base = PlantParams::default().initial.angles;
    let pose = InitialPose { x: 0.0, y: 0.0, yaw: 0.2, angles: base };
    let setup = Setup { pose, terrain: Terrain { bump: None }, step: h, ..PlantParams::default().setup() };
    let (mut reference, mut reduced) = (World::new(&setup), Reduced::new(&setup));
    reference.translate(Vector3::new(0.0, 0.0, 100.0));
    reduced.translate(Vector3::new(0.0, 0.0, 100.0));
    let (mut angle, mut rate) = (0.0_f64, 0.0_f64);
    for n in 1..=(1.0 / h).round() as usize {
        let q = swinging(n as f64 * h, &base);
        reference.step(&q);
        reduced.step(&q);
        angle = angle.max(reference.body_pose().1.angle_to(&reduced.body_pose().1));
        rate = rate.max(reduced.body_velocity().1.norm());
    }
    (angle, rate)
}

#[test]
fn in_free_flight_the_reference_turns_the_body_as_the_reduced_engine_does() {
    for h in [1e-3, 2.5e-4] {
        let (angle, rate) = apart(h);
        eprintln!("h = {h} s: orientations up to {angle:.2e} rad apart (body rates up to {rate:.3} rad/s)");
        assert!(angle < 1e-3, "at h = {h} s the engines' body orientations differ by {angle:.2e} rad");
    }
}
